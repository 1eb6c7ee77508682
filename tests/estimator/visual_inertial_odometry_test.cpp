// The estimator on a simulated forest flight with bad input — NaN and out-of-order IMU
// samples, dropped, repeated and featureless frames, an IMU gap: counted and survived.
// (The 200 m drift test: vio_forest_flight_test.cpp.)
#include "canopy/estimator/vio/visual_inertial_odometry.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "simulated_sequence.hpp"

namespace canopy::estimator::vio {
namespace {

VioOptions options_for(const test::SimulatedSequence& sequence) {
  VioOptions o;
  o.camera = sequence.camera();
  o.T_SC = sequence.T_SC();
  o.imu = sequence.imu_noise();
  return o;
}

TEST(VisualInertialOdometry, CountsAndSurvivesBadInput) {
  test::SequenceOptions so;
  so.duration_s = 8;
  const test::SimulatedSequence sequence(so);
  VisualInertialOdometry vio(options_for(sequence));
  const auto& camera = sequence.camera();
  const int w = camera.width, h = camera.height;
  const std::vector<std::uint8_t> black(static_cast<std::size_t>(w) * h, 0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::size_t next = 0;
  int updates = 0;
  std::optional<VioUpdate> first, last;
  for (std::size_t f = 0; f < sequence.frame_stamps().size(); ++f) {
    const std::int64_t stamp = sequence.frame_stamps()[f];
    while (next < sequence.imu().size() && sequence.imu()[next].stamp_ns <= stamp) {
      ImuMeasurement s = sequence.imu()[next++];
      if (next % 97 == 0) s.angular_velocity.x() = nan;  // a corrupt sample now and then
      if (f >= 60 && f < 63) continue;                   // a 0.2 s IMU gap
      EXPECT_EQ(vio.add_imu(s), s.angular_velocity.allFinite());
      if (next % 89 == 0) {
        EXPECT_FALSE(vio.add_imu(s));  // the same sample again: out of order
      }
    }
    if (f % 17 == 5) continue;  // dropped frame
    const auto images = sequence.render(f);
    const bool dark = f >= 40 && f < 44;  // the camera sees nothing (lens covered, sky)
    const GrayImage left{w, h, w, dark ? black.data() : images.left.data()};
    const GrayImage right{w, h, w, dark ? black.data() : images.right.data()};
    if (auto u = vio.add_frame(stamp, left, right)) {
      ++updates;
      if (!first) first = u;
      last = u;
    }
    if (f == 30) {
      EXPECT_FALSE(vio.add_frame(stamp, left, right));  // the same frame twice
    }
  }
  const VioCounters& c = vio.counters();
  EXPECT_GT(c.imu_non_finite, 0u);
  EXPECT_GT(c.imu_out_of_order, 0u);
  EXPECT_GE(c.imu_gaps, 1u);
  EXPECT_EQ(c.frames_out_of_order, 1u);
  EXPECT_GE(c.lost_frames, 4u);  // the dark frames
  EXPECT_GE(c.recoveries, 1u);
  ASSERT_TRUE(last);
  EXPECT_EQ(last->status, TrackingStatus::kTracking);
  EXPECT_GT(updates, 90);  // every frame delivered after initialisation gives an update
  // Still where the truth is (first poses aligned), after all that.
  const Eigen::Isometry3d aligned =
      sequence.T_WS(first->latest.stamp_ns * 1e-9) * first->latest.T_WS.inverse() * last->latest.T_WS;
  const double error_m =
      (aligned.translation() - sequence.T_WS(last->latest.stamp_ns * 1e-9).translation()).norm();
  RecordProperty("end_error_m", std::to_string(error_m));
  EXPECT_LT(error_m, 0.3);
}

}  // namespace
}  // namespace canopy::estimator::vio
