#include "canopy/depth/depth_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace canopy::depth {
namespace {

TEST(DepthModel, DefaultsAreValidAndExact) {
  std::string error;
  EXPECT_TRUE(DepthModelOptions{}.IsValid(&error)) << error;
  std::vector<float> depth = {1.0f, 5.0f, NAN, INFINITY};
  std::mt19937_64 rng(1);
  apply_depth_model(depth, {}, rng);
  EXPECT_EQ(depth[0], 1.0f);
  EXPECT_EQ(depth[1], 5.0f);
  EXPECT_TRUE(std::isnan(depth[2]));
  EXPECT_EQ(depth[3], INFINITY);
}

// The error's spread grows with z²; depth beyond the cut becomes +Inf (out of range, REP 117).
TEST(DepthModel, NoiseGrowsWithDepthSquaredAndCut) {
  DepthModelOptions options{0.01, 6.5};
  std::mt19937_64 rng(2);
  for (const float z : {2.0f, 6.0f}) {
    std::vector<float> depth(20000, z);
    apply_depth_model(depth, options, rng);
    double sq = 0;
    for (const float d : depth) sq += (d - z) * (d - z);
    EXPECT_NEAR(std::sqrt(sq / depth.size()), 0.01 * z * z, 0.05 * 0.01 * z * z);
  }
  std::vector<float> far = {7.0f, INFINITY, NAN};
  apply_depth_model(far, options, rng);
  EXPECT_EQ(far[0], INFINITY);
  EXPECT_EQ(far[1], INFINITY);
  EXPECT_TRUE(std::isnan(far[2]));
}

}  // namespace
}  // namespace canopy::depth
