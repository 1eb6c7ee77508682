// Message types on Canopy topics are plain C++ types. A topic is typed by the name
// MessageTraits<T>::name() gives; specialise MessageTraits to give a stable, readable
// name (the IDL-generated types use their ROS 2 names, e.g. "sensor_msgs/msg/Imu").
// Error logs show a message's stamp when the type has `Time stamp` or
// `int64_t stamp_ns` members, or when MessageTraits<T>::stamp is provided.
#pragma once

#include <concepts>
#include <cstdint>
#include <optional>
#include <string>
#include <typeinfo>

#include "canopy/time.hpp"

namespace canopy {

// The readable (demangled) C++ name of a type, e.g. "canopy::example::Sample".
std::string demangled_type_name(const std::type_info& type);

template <class T>
struct MessageTraits {
  static std::string name() { return demangled_type_name(typeid(T)); }
};

template <class T>
concept HasTimeStamp = requires(const T& m) {
  { m.stamp } -> std::convertible_to<Time>;
};
template <class T>
concept HasNanosecondStamp = requires(const T& m) {
  { m.stamp_ns } -> std::convertible_to<std::int64_t>;
};
template <class T>
concept HasStampTrait = requires(const T& m) {
  { MessageTraits<T>::stamp(m) } -> std::convertible_to<Time>;
};

// The message's own stamp, when its type has one (used in error reports).
template <class T>
std::optional<Time> message_stamp(const T& message) {
  if constexpr (HasStampTrait<T>) {
    return MessageTraits<T>::stamp(message);
  } else if constexpr (HasTimeStamp<T>) {
    return Time{message.stamp};
  } else if constexpr (HasNanosecondStamp<T>) {
    return Time{static_cast<std::int64_t>(message.stamp_ns)};
  } else {
    return std::nullopt;
  }
}

}  // namespace canopy
