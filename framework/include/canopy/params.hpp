// Component parameters: each is declared once, in Component::configure, with its
// name, type, default, description and bounds (the schema). The graph's values are
// validated against that schema before anything runs. Nested YAML maps are reached
// with dotted names: `camera.fx` reads `params: {camera: {fx: 380}}`.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

namespace canopy {

enum class ParamType { boolean, integer, real, text, integer_list, real_list, text_list };

// "bool", "int", "double", "string", "int[]", "double[]", "string[]".
std::string_view to_string(ParamType type);

using ParamValue = std::variant<bool, std::int64_t, double, std::string, std::vector<std::int64_t>,
                                std::vector<double>, std::vector<std::string>>;

ParamType type_of(const ParamValue& value);
// YAML-like rendering: `true`, `3`, `0.5`, `"text"`, `[1, 2]`.
std::string to_string(const ParamValue& value);

// Bounds of a numeric parameter (each element of a list) and, for text, the
// allowed values. An empty Bounds accepts everything of the right type.
struct Bounds {
  std::optional<double> min;
  std::optional<double> max;
  std::vector<std::string> allowed;

  static Bounds range(double lo, double hi) { return Bounds{lo, hi, {}}; }
  static Bounds at_least(double lo) { return Bounds{lo, std::nullopt, {}}; }
  static Bounds one_of(std::vector<std::string> values) {
    return Bounds{std::nullopt, std::nullopt, std::move(values)};
  }
  bool empty() const { return !min && !max && allowed.empty(); }
};

// "" when `value` satisfies `bounds`, else what was violated
// ("must be in [0.1, 1000]", "must be one of: vio, slam").
std::string check_bounds(const ParamValue& value, const Bounds& bounds);
// "[0.1, 1000]", ">= 0", "one of: a, b", or "" for no bounds.
std::string describe(const Bounds& bounds);

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::real;
  ParamValue default_value;
  std::string description;
  Bounds bounds;
};

namespace detail {

template <class T>
constexpr ParamType param_type_for() {
  if constexpr (std::is_same_v<T, bool>) {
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
                  "unsupported parameter type: use bool, an integer, double, "
                  "std::string or a std::vector of int64_t, double or std::string");
  }
}

template <class T>
ParamValue to_param_value(const T& value) {
  if constexpr (std::is_same_v<T, bool>) {
    return ParamValue{value};
  } else if constexpr (std::is_integral_v<T>) {
    return ParamValue{static_cast<std::int64_t>(value)};
  } else if constexpr (std::is_floating_point_v<T>) {
    return ParamValue{static_cast<double>(value)};
  } else {
    return ParamValue{value};
  }
}

template <class T>
T from_param_value(const ParamValue& value) {
  if constexpr (std::is_same_v<T, bool>) {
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
