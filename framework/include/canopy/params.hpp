// Component parameters: each is declared once, in Component::configure, with its
// name, type, default, description and bounds (the schema) — one at a time, or every
// field of an options struct at once (canopy/fields.hpp). The graph's values are
// validated against that schema before anything runs. Nested YAML maps are reached
// with dotted names: `camera.fx` reads `params: {camera: {fx: 380}}`.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

#include "canopy/bounds.hpp"
#include "canopy/enum_names.hpp"

namespace canopy {

enum class ParamType { boolean, integer, real, text, integer_list, real_list, text_list };

// "bool", "int", "double", "string", "int[]", "double[]", "string[]".
std::string_view to_string(ParamType type);

using ParamValue = std::variant<bool, std::int64_t, double, std::string, std::vector<std::int64_t>,
                                std::vector<double>, std::vector<std::string>>;

ParamType type_of(const ParamValue& value);
// YAML-like rendering: `true`, `3`, `0.5`, `"text"`, `[1, 2]`.
std::string to_string(const ParamValue& value);

// "" when `value` satisfies `bounds`, else what was violated
// ("must be in [0.1, 1000]", "must be one of: vio, slam").
std::string check_bounds(const ParamValue& value, const Bounds& bounds);
// "in [0.1, 1000]", ">= 0", "one of: a, b", "of 3 elements", or "" for no bounds.
std::string describe(const Bounds& bounds);

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::real;
  ParamValue default_value;
  std::string description;
  Bounds bounds;
};

namespace detail {

// A fixed-size vector of doubles: std::array<double, N>, or a fixed-size column vector
// type such as Eigen::Vector3d (found by its SizeAtCompileTime, without Eigen here).
template <class T>
struct fixed_real_vector : std::false_type {};
template <std::size_t N>
struct fixed_real_vector<std::array<double, N>> : std::true_type {
  static constexpr std::size_t size = N;
};
template <class T>
requires(std::is_same_v<typename T::Scalar, double>&& T::ColsAtCompileTime == 1 &&
         T::SizeAtCompileTime > 0) struct fixed_real_vector<T> : std::true_type {
  static constexpr std::size_t size = T::SizeAtCompileTime;
};

template <class T>
constexpr ParamType param_type_for() {
  if constexpr (NamedEnum<T>) {
    return ParamType::text;
  } else if constexpr (fixed_real_vector<T>::value) {
    return ParamType::real_list;
  } else if constexpr (std::is_same_v<T, bool>) {
    return ParamType::boolean;
  } else if constexpr (std::is_integral_v<T>) {
    return ParamType::integer;
  } else if constexpr (std::is_floating_point_v<T>) {
    return ParamType::real;
  } else if constexpr (std::is_same_v<T, std::string>) {
    return ParamType::text;
  } else if constexpr (std::is_same_v<T, std::vector<std::int64_t>>) {
    return ParamType::integer_list;
  } else if constexpr (std::is_same_v<T, std::vector<double>>) {
    return ParamType::real_list;
  } else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
    return ParamType::text_list;
  } else {
    static_assert(!sizeof(T),
                  "unsupported parameter type: use bool, an integer, double, std::string, "
                  "a fixed-size vector of doubles (std::array, Eigen), a named enum (enum_names.hpp) "
                  "or a std::vector of int64_t, double or std::string");
  }
}

// What a parameter of type T adds to its declared bounds: a list's length, an enum's names.
template <class T>
Bounds implied_bounds(Bounds bounds) {
  if constexpr (NamedEnum<T>) {
    if (bounds.allowed.empty()) bounds.allowed = enum_name_list<T>();
  } else if constexpr (fixed_real_vector<T>::value) {
    bounds.length = fixed_real_vector<T>::size;
  }
  return bounds;
}

template <class T>
ParamValue to_param_value(const T& value) {
  if constexpr (NamedEnum<T>) {
    return ParamValue{std::string(name_of(value))};
  } else if constexpr (fixed_real_vector<T>::value) {
    return ParamValue{std::vector<double>(value.data(), value.data() + fixed_real_vector<T>::size)};
  } else if constexpr (std::is_same_v<T, bool>) {
    return ParamValue{value};
  } else if constexpr (std::is_integral_v<T>) {
    return ParamValue{static_cast<std::int64_t>(value)};
  } else if constexpr (std::is_floating_point_v<T>) {
    return ParamValue{static_cast<double>(value)};
  } else {
    return ParamValue{value};
  }
}

// `value` passed implied_bounds<T>: an enum's name is one of its table, an array's
// list has its length.
template <class T>
T from_param_value(const ParamValue& value) {
  if constexpr (NamedEnum<T>) {
    return *enum_from_name<T>(std::get<std::string>(value));
  } else if constexpr (fixed_real_vector<T>::value) {
    const auto& list = std::get<std::vector<double>>(value);
    T vector{};
    std::copy_n(list.begin(), fixed_real_vector<T>::size, vector.data());
    return vector;
  } else if constexpr (std::is_same_v<T, bool>) {
    return std::get<bool>(value);
  } else if constexpr (std::is_integral_v<T>) {
    return static_cast<T>(std::get<std::int64_t>(value));
  } else if constexpr (std::is_floating_point_v<T>) {
    return static_cast<T>(std::get<double>(value));
  } else {
    return std::get<T>(value);
  }
}

}  // namespace detail
}  // namespace canopy
