#include "canopy/sim/forest.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace canopy::sim {
namespace {

TEST(ForestOptions, DefaultsAreValid) {
  std::string error;
  EXPECT_TRUE(ForestOptions{}.IsValid(&error)) << error;
}

TEST(ForestOptions, RefusesImpossibleDensity) {
  ForestOptions options;
  options.trees_per_hectare = 5000;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_THAT(error, ::testing::HasSubstr("too dense for min_spacing_m 2"));
  EXPECT_THROW(generate_forest(options), std::invalid_argument);
}

// The paper's forest: 378 trees/ha on 128 m × 128 m is 620 trees; spacing and start zone hold.
TEST(GenerateForest, DensitySpacingAndStartZone) {
  const Forest forest = generate_forest(ForestOptions{});
  EXPECT_NEAR(forest.trees_per_hectare(), 378.0, 378.0 * 0.03);
  EXPECT_EQ(forest.trees.size(), 619u);  // round(378 · 1.6384 ha); the paper rounds to 620
  for (std::size_t i = 0; i < forest.trees.size(); ++i) {
    const Tree& a = forest.trees[i];
    EXPECT_GE(std::hypot(a.x, a.y), 3.0);
    EXPECT_GE(a.radius, 0.08);
    EXPECT_LE(a.radius, 0.35);
    EXPECT_LE(std::abs(a.x), 64.0);
    for (std::size_t j = i + 1; j < forest.trees.size(); ++j) {
      ASSERT_GE(std::hypot(a.x - forest.trees[j].x, a.y - forest.trees[j].y), 2.0) << i << " " << j;
    }
  }
}

TEST(GenerateForest, SameSeedSameForest) {
  ForestOptions options;
  options.size_m = 40;
  const auto a = generate_forest(options), b = generate_forest(options);
  options.seed = 2;
  const auto c = generate_forest(options);
  EXPECT_EQ(trees_csv(a), trees_csv(b));
  EXPECT_NE(trees_csv(a), trees_csv(c));
}

TEST(Exports, CsvAndPly) {
  ForestOptions options;
  options.size_m = 20;
  options.trees_per_hectare = 100;  // 4 trees
  const Forest forest = generate_forest(options);
  const std::string csv = trees_csv(forest);
  EXPECT_TRUE(csv.starts_with("x,y,radius,height\n"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);
  const std::string ply = world_ply(forest, 8);
  EXPECT_THAT(ply, ::testing::HasSubstr("element vertex " + std::to_string(4 + 4 * 17)));
  EXPECT_THAT(ply, ::testing::HasSubstr("element face " + std::to_string(2 + 4 * 24)));
}

}  // namespace
}  // namespace canopy::sim
