// The estimator on a simulated forest flight with bad input — NaN and out-of-order IMU
// samples, dropped, repeated and featureless frames, an IMU gap: counted and survived.
// (The 200 m drift test: vio_forest_flight_test.cpp.)
#include "canopy/estimator/vio/visual_inertial_odometry.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <set>

#include "simulated_sequence.hpp"
#include "vio_evaluation.hpp"

namespace canopy::estimator::vio {
namespace {

using test::options_for;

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
  const Eigen::Isometry3d aligned = sequence.T_WS(static_cast<double>(first->latest.stamp_ns) * 1e-9) *
                                    first->latest.T_WS.inverse() * last->latest.T_WS;
  const double error_m =
      (aligned.translation() - sequence.T_WS(static_cast<double>(last->latest.stamp_ns) * 1e-9).translation())
          .norm();
  RecordProperty("end_error_m", std::to_string(error_m));
  EXPECT_LT(error_m, 0.3);
}

// The first seconds' few keyframes cannot tell the attitude from the accelerometer bias:
// a start must not trade one for the other. Measured on these four straight starts (10 m,
// mission camera, iteration-bounded so that the machine's load does not change them): the
// bias within 0.027 m/s² and the height within 5.3 cm. (Before keypoints were tracked as
// corners only, with a strict match ratio, the initial bias prior made the difference
// here: without it the bias reached 0.16 m/s² and the height 10 cm. Now the start holds
// with or without it, within 0.031 m/s² and 4.5 cm.)
TEST(VisualInertialOdometry, AStraightStartKeepsTheAccelerometerBiasAndTheHeight) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    test::SequenceOptions so = test::mission_camera_options(6, seed);
    so.path = test::SequencePath::straight;
    const test::SimulatedSequence sequence(so);
    VioOptions options = options_for(sequence);
    options.max_optimisation_time_s = 0;
    const test::VioRun run = test::run_vio(sequence, options);
    ASSERT_GE(run.frames, 3) << "seed " << seed;
    EXPECT_LT(run.latest.accel_bias.norm(), 0.04) << "seed " << seed;
    EXPECT_LT(std::abs(run.end_error_m.z()), 0.07) << "seed " << seed;
  }
}

// A loop closure moves the window rigidly: the estimator goes on from there as if W had
// been moved under it — each later estimate the unmoved one's, moved (up to what the
// matching and the bounded optimisation make of rounding: measured up to 6 cm and 0.6°,
// against a move of 0.58 m and 5.7° that a window snapping back would show) — and hands
// out the new keyframes' keypoints for the loop closer.
TEST(VisualInertialOdometry, AMovedWindowGoesOnWhereItWasMoved) {
  const test::SequenceOptions so = test::mission_camera_options(6);
  const test::SimulatedSequence sequence(so);
  VioOptions options = options_for(sequence);
  options.max_optimisation_time_s = 0;  // the same iterations in both
  VisualInertialOdometry moved(options), unmoved(options);
  Eigen::Isometry3d T_WnewW = Eigen::Isometry3d::Identity();
  T_WnewW.linear() = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T_WnewW.translation() = Eigen::Vector3d(0.5, -0.3, 0.1);
  const int w = so.width, h = so.height;
  std::size_t next = 0;
  int keyframes_with_keypoints = 0, compared = 0;
  for (std::size_t f = 0; f < sequence.frame_stamps().size(); ++f) {
    const std::int64_t stamp = sequence.frame_stamps()[f];
    for (; next < sequence.imu().size() && sequence.imu()[next].stamp_ns <= stamp; ++next) {
      moved.add_imu(sequence.imu()[next]);
      unmoved.add_imu(sequence.imu()[next]);
    }
    const auto images = sequence.render(f);
    const GrayImage left{w, h, w, images.left.data()}, right{w, h, w, images.right.data()};
    const auto a = moved.add_frame(stamp, left, right);
    const auto b = unmoved.add_frame(stamp, left, right);
    ASSERT_EQ(a.has_value(), b.has_value());
    if (!a) continue;
    if (a->latest.keyframe && a->changed.back().id == a->latest.id) {
      keyframes_with_keypoints += !a->keyframe_keypoints.empty();
    }
    if (f == 45) {
      moved.move_window(T_WnewW);
      const VioState p = *moved.propagated(), q = *unmoved.propagated();
      EXPECT_TRUE(p.T_WS.isApprox(T_WnewW * q.T_WS, 1e-9));
      EXPECT_TRUE(p.velocity_W.isApprox(T_WnewW.linear() * q.velocity_W, 1e-9));
    }
    if (f > 45) {
      const Eigen::Isometry3d expected = T_WnewW * b->latest.T_WS;
      EXPECT_LT((a->latest.T_WS.translation() - expected.translation()).norm(), 0.1) << "frame " << f;
      EXPECT_LT(Eigen::AngleAxisd(a->latest.T_WS.linear().transpose() * expected.linear()).angle(), 0.02);
      ++compared;
    }
  }
  EXPECT_GE(compared, 30);
  EXPECT_GT(keyframes_with_keypoints, 2);
}

// Keyframes leaving the window stay as pose-graph frames: each update carries them among
// its changed states (oldest first, at most pose_graph_frames beyond the window's
// keyframes) and each of them in a covisibility edge with the keyframe it shared most
// landmarks with; with pose_graph_frames 0 none stay.
TEST(VisualInertialOdometry, KeyframesLeavingTheWindowStayAsPoseGraphFrames) {
  test::SequenceOptions so;
  so.duration_s = 8;
  const test::SimulatedSequence sequence(so);
  for (const int pose_graph_frames : {4, 0}) {
    SCOPED_TRACE(pose_graph_frames);
    VioOptions options = options_for(sequence);
    options.pose_graph_frames = pose_graph_frames;
    options.max_optimisation_time_s = 0;
    VisualInertialOdometry vio(options);
    const int w = so.width, h = so.height;
    std::size_t next = 0, most_keyframes = 0;
    for (std::size_t f = 0; f < sequence.frame_stamps().size(); ++f) {
      const std::int64_t stamp = sequence.frame_stamps()[f];
      for (; next < sequence.imu().size() && sequence.imu()[next].stamp_ns <= stamp; ++next)
        vio.add_imu(sequence.imu()[next]);
      const auto images = sequence.render(f);
      const auto update = vio.add_frame(stamp, {w, h, w, images.left.data()}, {w, h, w, images.right.data()});
      if (!update) continue;
      std::set<std::uint64_t> keyframes, covisible;
      for (std::size_t k = 0; k < update->changed.size(); ++k) {
        if (k > 0) {
          EXPECT_LT(update->changed[k - 1].id, update->changed[k].id);
        }
        if (update->changed[k].keyframe) keyframes.insert(update->changed[k].id);
      }
      for (const VioCovisibility& e : update->covisibility) covisible.insert({e.from_id, e.to_id});
      ASSERT_LE(keyframes.size(), static_cast<std::size_t>(options.keyframes + pose_graph_frames));
      most_keyframes = std::max(most_keyframes, keyframes.size());
      if (keyframes.size() > 1) {
        for (const std::uint64_t id : keyframes) EXPECT_TRUE(covisible.contains(id)) << "keyframe " << id;
      }
    }
    EXPECT_EQ(most_keyframes, static_cast<std::size_t>(options.keyframes + pose_graph_frames));
  }
}

}  // namespace
}  // namespace canopy::estimator::vio
