#include "canopy/params.hpp"

#include <gtest/gtest.h>

namespace canopy {
namespace {

// Numeric bounds apply to scalars and to every element of a list.
TEST(CheckBounds, NumbersAndLists) {
  EXPECT_EQ(check_bounds(ParamValue{5.0}, Bounds::range(0, 10)), "");
  EXPECT_EQ(check_bounds(ParamValue{std::int64_t{11}}, Bounds::range(0, 10)), "must be in [0, 10], got 11");
  EXPECT_EQ(check_bounds(ParamValue{-1.0}, Bounds::at_least(0)), "must be >= 0, got -1");
  EXPECT_EQ(check_bounds(ParamValue{std::vector<double>{1, 2, 30}}, Bounds::range(0, 10)),
            "element 2 must be in [0, 10], got 30");
  EXPECT_EQ(check_bounds(ParamValue{true}, Bounds::range(0, 1)), "");
}

// Text parameters may be restricted to a set of values.
TEST(CheckBounds, AllowedText) {
  const auto modes = Bounds::one_of({"vio", "slam"});
  EXPECT_EQ(check_bounds(ParamValue{std::string("vio")}, modes), "");
  EXPECT_EQ(check_bounds(ParamValue{std::string("x")}, modes), "must be one of: vio, slam, got \"x\"");
}

// Values and types render as a user would write them.
TEST(ParamValue, RendersLikeYaml) {
  EXPECT_EQ(to_string(ParamValue{std::vector<std::int64_t>{1, 2}}), "[1, 2]");
  EXPECT_EQ(to_string(ParamValue{std::string("a")}), "\"a\"");
  EXPECT_EQ(to_string(ParamValue{false}), "false");
  EXPECT_EQ(type_of(ParamValue{std::vector<std::string>{}}), ParamType::text_list);
  EXPECT_EQ(to_string(ParamType::real_list), "double[]");
  EXPECT_EQ(detail::param_type_for<int>(), ParamType::integer);
}

}  // namespace
}  // namespace canopy
