#include "yaml_values.hpp"

#include <gtest/gtest.h>

namespace canopy::detail {
namespace {

std::optional<ParamValue> convert(const std::string& yaml, ParamType type, std::string* why) {
  return param_value_from_yaml(YAML::Load(yaml), type, why);
}

// Scalars convert by the declared type; integers are valid doubles, not the reverse.
TEST(ParamValueFromYaml, ConvertsByDeclaredType) {
  std::string why;
  EXPECT_EQ(std::get<double>(*convert("3", ParamType::real, &why)), 3.0);
  EXPECT_EQ(std::get<std::int64_t>(*convert("-4", ParamType::integer, &why)), -4);
  EXPECT_EQ(std::get<bool>(*convert("true", ParamType::boolean, &why)), true);
  EXPECT_EQ(std::get<std::string>(*convert("hello", ParamType::text, &why)), "hello");
  EXPECT_EQ(std::get<std::vector<double>>(*convert("[1, 2.5]", ParamType::real_list, &why)),
            (std::vector<double>{1.0, 2.5}));
  EXPECT_FALSE(convert("2.5", ParamType::integer, &why));
  EXPECT_EQ(why, "expected an integer, got '2.5'");
}

// Wrong shapes and NaN are refused with the reason.
TEST(ParamValueFromYaml, RefusesWrongShapesAndNan) {
  std::string why;
  EXPECT_FALSE(convert("abc", ParamType::real, &why));
  EXPECT_EQ(why, "expected a number, got 'abc'");
  EXPECT_FALSE(convert(".nan", ParamType::real, &why));
  EXPECT_FALSE(convert("[1, x]", ParamType::real_list, &why));
  EXPECT_EQ(why, "element 1 is not a number: 'x'");
  EXPECT_FALSE(convert("{a: 1}", ParamType::real, &why));
  EXPECT_EQ(why, "expected a double, got a map");
  EXPECT_FALSE(convert("yes", ParamType::boolean, &why));
}

// Locations are 1-based line and column of the node.
TEST(LocationOf, OneBased) {
  const YAML::Node root = YAML::Load("a:\n  b: 3\n");
  EXPECT_EQ(location_of(root["a"]["b"], "f.yaml").str(), "f.yaml:2:6");
}

}  // namespace
}  // namespace canopy::detail
