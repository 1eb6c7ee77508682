// builtin_interfaces/Time <-> canopy::Time (int64 nanoseconds).
#pragma once

#include "builtin_interfaces/msg/Time.h"
#include "canopy/time.hpp"

namespace canopy::msgs {

inline Time from_msg(const builtin_interfaces::msg::Time& stamp) {
  return Time{std::int64_t{stamp.sec()} * 1'000'000'000 + stamp.nanosec()};
}

// Negative times round toward -inf so nanosec stays in [0, 1e9), as ROS 2 requires.
inline builtin_interfaces::msg::Time to_msg(Time t) {
  std::int64_t sec = t.ns / 1'000'000'000;
  std::int64_t nsec = t.ns % 1'000'000'000;
  if (nsec < 0) {
    nsec += 1'000'000'000;
    --sec;
  }
  builtin_interfaces::msg::Time stamp;
  stamp.sec(static_cast<std::int32_t>(sec));
  stamp.nanosec(static_cast<std::uint32_t>(nsec));
  return stamp;
}

}  // namespace canopy::msgs
