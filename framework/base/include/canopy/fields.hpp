// Options structs list their fields once — name, the field itself (its value is the
// default), help and bounds — in the spirit of Drake's name-value visitors
// (Serialize(Archive*)). A component's adapter declares all of them as parameters with
// one Context::params(options) call; tests and tools can walk them too:
//   struct MissionOptions {
//     double tolerance_m = 1.0;
//     template <class Visit>
//     void visit_fields(Visit&& visit) {
//       visit(field("tolerance_m", tolerance_m, "a goal is reached within this distance [m]",
//                   Bounds::range(0.01, 100)));
//     }
//   };
// Field types: bool, integers, double, std::string, fixed-size vectors of doubles
// (std::array<double, N>, Eigen::Vector3d: a list of exactly N numbers), std::vector
// of int64_t, double or std::string, and enums with an enum_names table
// (enum_names.hpp). Plain C++: core libraries use it without the framework.
#pragma once

#include <sstream>
#include <string>
#include <string_view>

#include "canopy/bounds.hpp"
#include "canopy/enum_names.hpp"

namespace canopy {

template <class T>
struct Field {
  std::string_view name;
  T& value;
  std::string_view help;
  Bounds bounds;
};

template <class T>
Field<T> field(std::string_view name, T& value, std::string_view help, Bounds bounds = {}) {
  return Field<T>{name, value, help, std::move(bounds)};
}

// For IsValid(std::string* error): sets *error (when given) to the parts, streamed one
// after the other, and returns false —
//   return invalid(error, "MissionOptions: tolerance_m must be > 0, got ", tolerance_m);
template <class... Parts>
bool invalid(std::string* error, const Parts&... parts) {
  if (error != nullptr) {
    std::ostringstream out;
    (out << ... << parts);
    *error = out.str();
  }
  return false;
}

}  // namespace canopy
