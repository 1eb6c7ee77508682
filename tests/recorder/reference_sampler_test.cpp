#include "canopy/recorder/reference_sampler.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace canopy::recorder {
namespace {

std::vector<PoseSample> two_states() {
  const Eigen::Quaterniond turned(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()));
  return {{1.0, {0, 0, 1}, Eigen::Quaterniond::Identity()}, {3.0, {4, 0, 1}, turned}};
}

TEST(SampleReference, InterpolatesBetweenStates) {
  const auto s = sample_reference(two_states(), 2.0);
  ASSERT_TRUE(s);
  EXPECT_DOUBLE_EQ(s->t, 2.0);
  EXPECT_TRUE(s->position.isApprox(Eigen::Vector3d(2, 0, 1)));
  EXPECT_NEAR(Eigen::AngleAxisd(s->orientation).angle(), std::numbers::pi / 4, 1e-12);
}

TEST(SampleReference, HoldsTheEndsAndNeedsStates) {
  EXPECT_TRUE(sample_reference(two_states(), 0.0)->position.isApprox(Eigen::Vector3d(0, 0, 1)));
  const auto after = sample_reference(two_states(), 9.0);
  EXPECT_TRUE(after->position.isApprox(Eigen::Vector3d(4, 0, 1)));
  EXPECT_DOUBLE_EQ(after->t, 9.0);
  EXPECT_FALSE(sample_reference({}, 1.0));
}

}  // namespace
}  // namespace canopy::recorder
