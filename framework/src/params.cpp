#include "canopy/params.hpp"

#include <sstream>

namespace canopy {

std::string_view to_string(ParamType type) {
  switch (type) {
    case ParamType::boolean:
      return "bool";
    case ParamType::integer:
      return "int";
    case ParamType::real:
      return "double";
    case ParamType::text:
      return "string";
    case ParamType::integer_list:
      return "int[]";
    case ParamType::real_list:
      return "double[]";
    case ParamType::text_list:
      return "string[]";
  }
  return "?";
}

ParamType type_of(const ParamValue& value) {
  return static_cast<ParamType>(value.index());  // variant order == enum order
}

namespace {

void render(std::ostream& out, bool v) { out << (v ? "true" : "false"); }
void render(std::ostream& out, std::int64_t v) { out << v; }
void render(std::ostream& out, double v) { out << v; }
void render(std::ostream& out, const std::string& v) { out << '"' << v << '"'; }
template <class T>
void render(std::ostream& out, const std::vector<T>& values) {
  out << '[';
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) out << ", ";
    render(out, values[i]);
  }
  out << ']';
}

std::string format_number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

std::string check_number(double v, const Bounds& bounds) {
  if ((bounds.min && v < *bounds.min) || (bounds.max && v > *bounds.max)) {
    return "must be " + describe(bounds) + ", got " + format_number(v);
  }
  return {};
}

std::string check_text(const std::string& v, const Bounds& bounds) {
  if (bounds.allowed.empty()) return {};
  for (const auto& a : bounds.allowed) {
    if (a == v) return {};
  }
  return "must be " + describe(bounds) + ", got \"" + v + "\"";
}

}  // namespace

std::string to_string(const ParamValue& value) {
  std::ostringstream out;
  std::visit([&](const auto& v) { render(out, v); }, value);
  return out.str();
}

std::string describe(const Bounds& bounds) {
  std::vector<std::string> parts;
  if (!bounds.allowed.empty()) {
    std::string out = "one of: ";
    for (std::size_t i = 0; i < bounds.allowed.size(); ++i) {
      out += (i > 0 ? ", " : "") + bounds.allowed[i];
    }
    parts.push_back(out);
  }
  if (bounds.min && bounds.max) {
    parts.push_back("in [" + format_number(*bounds.min) + ", " + format_number(*bounds.max) + "]");
  } else if (bounds.min) {
    parts.push_back(">= " + format_number(*bounds.min));
  } else if (bounds.max) {
    parts.push_back("<= " + format_number(*bounds.max));
  }
  if (bounds.length > 0) parts.push_back("of " + std::to_string(bounds.length) + " elements");
  if (bounds.length_multiple > 0)
    parts.push_back("of a multiple of " + std::to_string(bounds.length_multiple) + " elements");
  std::string out;
  for (const auto& part : parts) out += (out.empty() ? "" : ", ") + part;
  return out;
}

std::string check_bounds(const ParamValue& value, const Bounds& bounds) {
  return std::visit(
      [&](const auto& v) -> std::string {
        using V = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<V, bool>) {
          return {};
        } else if constexpr (std::is_same_v<V, std::int64_t> || std::is_same_v<V, double>) {
          return check_number(static_cast<double>(v), bounds);
        } else if constexpr (std::is_same_v<V, std::string>) {
          return check_text(v, bounds);
        } else {
          if (bounds.length > 0 && v.size() != bounds.length)
            return "must have " + std::to_string(bounds.length) + " elements, got " +
                   std::to_string(v.size());
          if (bounds.length_multiple > 0 && (v.empty() || v.size() % bounds.length_multiple != 0))
            return "must have a positive multiple of " + std::to_string(bounds.length_multiple) +
                   " elements, got " + std::to_string(v.size());
          for (std::size_t i = 0; i < v.size(); ++i) {
            std::string why;
            if constexpr (std::is_same_v<typename V::value_type, std::string>) {
              why = check_text(v[i], bounds);
            } else {
              why = check_number(static_cast<double>(v[i]), bounds);
            }
            if (!why.empty()) return "element " + std::to_string(i) + " " + why;
          }
          return {};
        }
      },
      value);
}

}  // namespace canopy
