#include "yaml_values.hpp"

#include <cmath>
#include <cstdint>
#include <limits>

namespace canopy::detail {

namespace {

std::optional<bool> as_bool(const YAML::Node& n) {
  const std::string& s = n.Scalar();
  if (s == "true" || s == "True" || s == "TRUE") return true;
  if (s == "false" || s == "False" || s == "FALSE") return false;
  return std::nullopt;
}

std::optional<std::int64_t> as_integer(const YAML::Node& n) {
  const std::string& s = n.Scalar();
  if (s.empty()) return std::nullopt;
  std::size_t used = 0;
  try {
    const long long v = std::stoll(s, &used, 0);
    if (used != s.size()) return std::nullopt;
    return static_cast<std::int64_t>(v);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::optional<double> as_real(const YAML::Node& n) {
  const std::string& s = n.Scalar();
  if (s == ".inf" || s == ".Inf" || s == "+.inf") return std::numeric_limits<double>::infinity();
  if (s == "-.inf" || s == "-.Inf") return -std::numeric_limits<double>::infinity();
  if (s.empty() || s == ".nan" || s == ".NaN") return std::nullopt;  // NaN is never a valid setting
  std::size_t used = 0;
  try {
    const double v = std::stod(s, &used);
    if (used != s.size() || std::isnan(v)) return std::nullopt;
    return v;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

template <class T, class Convert>
std::optional<ParamValue> list_of(const YAML::Node& node, Convert convert, const char* element,
                                  std::string* why) {
  if (!node.IsSequence()) {
    *why = std::string("expected a list of ") + element + ", got " + yaml_excerpt(node);
    return std::nullopt;
  }
  std::vector<T> values;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const auto v = node[i].IsScalar() ? convert(node[i]) : std::nullopt;
    if (!v) {
      *why = "element " + std::to_string(i) + " is not a " + element + ": " + yaml_excerpt(node[i]);
      return std::nullopt;
    }
    values.push_back(*v);
  }
  return ParamValue{std::move(values)};
}

}  // namespace

std::optional<ParamValue> param_value_from_yaml(const YAML::Node& node, ParamType type, std::string* why) {
  const bool list =
      type == ParamType::integer_list || type == ParamType::real_list || type == ParamType::text_list;
  if (!list && !node.IsScalar()) {
    *why = "expected a " + std::string(to_string(type)) + ", got " + yaml_excerpt(node);
    return std::nullopt;
  }
  auto scalar = [&](auto value, const char* what) -> std::optional<ParamValue> {
    if (!value) {
      *why = std::string("expected ") + what + ", got '" + node.Scalar() + "'";
      return std::nullopt;
    }
    return ParamValue{*value};
  };
  switch (type) {
    case ParamType::boolean:
      return scalar(as_bool(node), "true or false");
    case ParamType::integer:
      return scalar(as_integer(node), "an integer");
    case ParamType::real:
      return scalar(as_real(node), "a number");
    case ParamType::text:
      return ParamValue{node.Scalar()};
    case ParamType::integer_list:
      return list_of<std::int64_t>(node, as_integer, "integer", why);
    case ParamType::real_list:
      return list_of<double>(node, as_real, "number", why);
    case ParamType::text_list:
      return list_of<std::string>(
          node, [](const YAML::Node& n) { return std::optional<std::string>(n.Scalar()); }, "string", why);
  }
  return std::nullopt;
}

SourceLocation location_of(const YAML::Node& node, const std::string& file) {
  const YAML::Mark mark = node.Mark();
  if (mark.is_null()) return SourceLocation{file, 0, 0};
  return SourceLocation{file, mark.line + 1, mark.column + 1};
}

std::string yaml_excerpt(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  return "a map";
}

}  // namespace canopy::detail
