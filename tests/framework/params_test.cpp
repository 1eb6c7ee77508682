#include "canopy/params.hpp"

#include <gtest/gtest.h>

namespace canopy {
namespace {

enum class Mode { vio, slam };
constexpr std::array<EnumName<Mode>, 2> enum_names(Mode) {
  return {{{Mode::vio, "vio"}, {Mode::slam, "slam"}}};
}

// Numeric bounds apply to scalars and to every element of a list.
TEST(CheckBounds, NumbersAndLists) {
  EXPECT_EQ(check_bounds(ParamValue{5.0}, Bounds::range(0, 10)), "");
  EXPECT_EQ(check_bounds(ParamValue{std::int64_t{11}}, Bounds::range(0, 10)), "must be in [0, 10], got 11");
  EXPECT_EQ(check_bounds(ParamValue{-1.0}, Bounds::at_least(0)), "must be >= 0, got -1");
  EXPECT_EQ(check_bounds(ParamValue{std::vector<double>{1, 2, 30}}, Bounds::range(0, 10)),
            "element 2 must be in [0, 10], got 30");
  EXPECT_EQ(check_bounds(ParamValue{true}, Bounds::range(0, 1)), "");
}

// Fixed-size lists: an exact length, or a multiple of one (x, y, z triples).
TEST(CheckBounds, ListLengths) {
  const Bounds three{.length = 3};
  EXPECT_EQ(check_bounds(ParamValue{std::vector<double>{1, 2, 3}}, three), "");
  EXPECT_EQ(check_bounds(ParamValue{std::vector<double>{1, 2}}, three), "must have 3 elements, got 2");
  const Bounds triples{.length_multiple = 3};
  EXPECT_EQ(check_bounds(ParamValue{std::vector<double>{1, 2, 3, 4, 5, 6}}, triples), "");
  EXPECT_EQ(check_bounds(ParamValue{std::vector<double>{}}, triples),
            "must have a positive multiple of 3 elements, got 0");
  EXPECT_EQ(describe(Bounds{.min = -1, .max = 1, .length = 3}), "in [-1, 1], of 3 elements");
}

// A fixed-size vector parameter is a list of its length; an enum parameter is one of
// its names.
TEST(ParamValue, FixedVectorsAndEnums) {
  using Vector = std::array<double, 3>;
  EXPECT_EQ(detail::param_type_for<Vector>(), ParamType::real_list);
  EXPECT_EQ(detail::implied_bounds<Vector>({}).length, 3u);
  EXPECT_EQ(to_string(detail::to_param_value(Vector{1, 2, 3})), "[1, 2, 3]");
  EXPECT_EQ(detail::from_param_value<Vector>(ParamValue{std::vector<double>{4, 5, 6}}), (Vector{4, 5, 6}));
  EXPECT_EQ(detail::param_type_for<Mode>(), ParamType::text);
  EXPECT_EQ(detail::implied_bounds<Mode>({}).allowed, (std::vector<std::string>{"vio", "slam"}));
  EXPECT_EQ(to_string(detail::to_param_value(Mode::slam)), "\"slam\"");
  EXPECT_EQ(detail::from_param_value<Mode>(ParamValue{std::string("vio")}), Mode::vio);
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
