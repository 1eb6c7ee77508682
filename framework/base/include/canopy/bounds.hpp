// Bounds of a parameter or of an options field (fields.hpp): the range of a number, or
// of each element of a list; the allowed values of a text; the length of a list. An
// empty Bounds accepts everything of the right type.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace canopy {

struct Bounds {
  std::optional<double> min;
  std::optional<double> max;
  std::vector<std::string> allowed;
  std::size_t length = 0;           // a list's exact length (0: any)
  std::size_t length_multiple = 0;  // a list's length is a positive multiple of this (0: any)

  static Bounds range(double lo, double hi) { return Bounds{lo, hi, {}}; }
  static Bounds at_least(double lo) { return Bounds{lo, std::nullopt, {}}; }
  static Bounds one_of(std::vector<std::string> values) {
    return Bounds{std::nullopt, std::nullopt, std::move(values)};
  }
  bool empty() const { return !min && !max && allowed.empty() && length == 0 && length_multiple == 0; }
};

}  // namespace canopy
