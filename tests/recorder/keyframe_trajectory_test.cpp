#include "canopy/recorder/keyframe_trajectory.hpp"

#include <gtest/gtest.h>

namespace canopy::recorder {
namespace {

PoseSample at(double t, double x) { return {t, {x, 0, 1.5}, Eigen::Quaterniond::Identity()}; }

// Frames that are not keyframes are left out; a loop closure's later estimate of a
// keyframe replaces the one it had while flying; the result is in time order.
TEST(KeyframeTrajectory, KeepsEveryKeyframesLastEstimate) {
  KeyframeTrajectory k;
  k.update(2, true, at(0.2, 1.0));
  k.update(3, false, at(0.3, 1.5));
  k.update(1, true, at(0.1, 0.5));
  k.update(5, true, at(0.5, 2.5));
  k.update(2, false, at(0.2, 1.1));  // re-estimated, whatever the update calls it now
  k.update(5, true, at(0.5, 2.0));   // moved by a loop closure
  ASSERT_EQ(k.size(), 3u);
  const auto s = k.samples();
  ASSERT_EQ(s.size(), 3u);
  EXPECT_DOUBLE_EQ(s[0].t, 0.1);
  EXPECT_DOUBLE_EQ(s[1].position.x(), 1.1);
  EXPECT_DOUBLE_EQ(s[2].position.x(), 2.0);
}

}  // namespace
}  // namespace canopy::recorder
