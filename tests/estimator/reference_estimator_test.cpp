#include "canopy/estimator/reference_estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "canopy/rig/rig_file.hpp"

namespace canopy::estimator {
namespace {

Eigen::Isometry3d pose_at(double x, double y, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, 1.5);
  return T;
}

TEST(ReferenceEstimatorOptions, DefaultsAreValid) {
  std::string error;
  EXPECT_TRUE(ReferenceEstimatorOptions{}.IsValid(&error)) << error;
}

// A 640×480 camera with f = 380 px looking forward, 10 cm ahead of S.
ReferenceEstimatorOptions with_forward_camera() {
  ReferenceEstimatorOptions options;
  options.camera = CovisibilityCamera{380, 640, 480, rig::camera_mount({0.10, 0.0475, 0}, {0, 0, 0})};
  return options;
}

// estimator.truth: estimates are the truth, keyframes every metre, consecutive keyframes covisible.
TEST(ReferenceEstimator, TruthKeyframesAndCovisibility) {
  ReferenceEstimator estimator(with_forward_camera());
  std::size_t edges = 0;
  for (int i = 0; i <= 100; ++i) {  // 10 m along +x at 0.1 m per frame
    const auto T = pose_at(0.1 * i, 0, 0);
    const auto update = estimator.update(i * 66'666'667LL, T, Eigen::Vector3d(1.5, 0, 0));
    EXPECT_TRUE(update.latest.T_WS.isApprox(T, 1e-12));
    for (const auto& e : update.new_edges) {
      EXPECT_GE(e.shared, 8u);
      ++edges;
    }
  }
  EXPECT_EQ(estimator.keyframes().size(), 11u);
  EXPECT_GE(edges, 10u);  // at least each keyframe with its predecessor
  // Looking the other way, a keyframe shares nothing with the first one (it sees the trunks' other side).
  const auto back = estimator.update(101 * 66'666'667LL, pose_at(10.0, 0, M_PI), Eigen::Vector3d::Zero());
  EXPECT_TRUE(back.latest.keyframe);  // rotation threshold
  for (const auto& e : back.new_edges) EXPECT_NE(e.from_id, estimator.keyframes().front().id);
}

// estimator.drift: the random-walk drift grows at about its configured rate of the
// distance travelled; a yaw drift bends the estimated track on top of it.
TEST(ReferenceEstimator, DriftGrowsWithDistance) {
  ReferenceEstimatorOptions options;
  options.drift_fraction = 0.01;
  ReferenceEstimator walk(options);
  options.drift_fraction = 0;
  options.yaw_drift_deg_per_m = 0.01;
  ReferenceEstimator bend(options);
  for (int i = 0; i <= 1000; ++i) {
    walk.update(i * 66'666'667LL, pose_at(0.1 * i, 0, 0), Eigen::Vector3d::Zero());
    bend.update(i * 66'666'667LL, pose_at(0.1 * i, 0, 0), Eigen::Vector3d::Zero());
  }
  EXPECT_NEAR(walk.distance_travelled_m(), 100.0, 1e-9);
  EXPECT_GT(walk.current_drift_m(), 0.7);  // 1 % of 100 m, along a wandering direction
  EXPECT_LE(walk.current_drift_m(), 1.0 + 1e-9);
  // Heading error k·s after s metres: the track bends sideways by ∫ k·s ds = k·s²/2.
  EXPECT_NEAR(bend.current_drift_m(), 0.01 * M_PI / 180 * 100 * 100 / 2, 0.01);
}

// The estimated velocity is the rate of the estimated position, drift included, as a
// VIO's is: a straight flight at 3 m/s with both drifts, the estimate's finite
// differences against the velocity it reports.
TEST(ReferenceEstimator, TheEstimatedVelocityIsTheRateOfTheEstimatedPosition) {
  ReferenceEstimatorOptions options;
  options.drift_fraction = 0.01;
  options.yaw_drift_deg_per_m = 0.05;
  ReferenceEstimator estimator(options);
  constexpr double kDt = 0.01, kSpeed = 3.0;
  const Eigen::Vector3d velocity(kSpeed, 0, 0);
  Eigen::Vector3d previous = Eigen::Vector3d::Zero();
  for (int i = 0; i <= 3000; ++i) {  // 90 m
    const auto update = estimator.update(i * 10'000'000LL, pose_at(kSpeed * kDt * i, 0, 0), velocity);
    const Eigen::Vector3d p = update.latest.T_WS.translation();
    if (i > 0)
      ASSERT_LT(((p - previous) / kDt - update.latest.velocity_W).norm(), 1e-3 * kSpeed) << "step " << i;
    previous = p;
  }
  EXPECT_GT(estimator.current_drift_m(), 0.5);
}

// The drifting estimate is locally consistent, as a VIO's is: a trunk seen from two
// viewpoints 6 m apart, each through the estimate of its time, lands in one place
// (up to the little drift accumulated in between). An orientation error alone would
// put it 6 m · sin(yaw error) apart — 0.5 m after 100 m at 0.05°/m.
TEST(ReferenceEstimator, ATrunkSeenFromTwoViewpointsLandsInOnePlace) {
  ReferenceEstimatorOptions options;
  options.drift_fraction = 0.01;
  options.yaw_drift_deg_per_m = 0.05;
  ReferenceEstimator estimator(options);
  const Eigen::Vector3d trunk(108, 1.5, 1.5);
  Eigen::Vector3d first_seen;
  for (int i = 0; i <= 1060; ++i) {
    const auto T = pose_at(0.1 * i, 0, 0);
    const auto update = estimator.update(i * 66'666'667LL, T, Eigen::Vector3d::Zero());
    const Eigen::Vector3d mapped = update.latest.T_WS * (T.inverse() * trunk);
    if (i == 1000) first_seen = mapped;
    if (i == 1060)
      EXPECT_LT((mapped - first_seen).norm(), 0.1) << mapped.transpose() << " vs " << first_seen.transpose();
  }
}

// Estimated − true position of each keyframe, by id.
std::map<std::uint64_t, Eigen::Vector3d> keyframe_errors(const ReferenceEstimator& estimator,
                                                         const std::vector<Eigen::Isometry3d>& truth) {
  std::map<std::uint64_t, Eigen::Vector3d> errors;
  for (std::size_t k = 0; k < estimator.keyframes().size(); ++k) {
    errors[estimator.keyframes()[k].id] =
        estimator.keyframes()[k].T_WS.translation() - truth[k].translation();
  }
  return errors;
}

// Out, back and out again (the paper's Table I mission): only when the camera faces the
// way it faced on the way out does it recognise the place, and the loop closes; the
// keyframes since are re-estimated, published as changed, and their drift relative to
// the recognised keyframe (the drift accumulated around the loop) shrinks.
TEST(ReferenceEstimator, LoopClosesWhereTheCameraSeesTheWayOutAgain) {
  ReferenceEstimatorOptions options = with_forward_camera();
  options.drift_fraction = 0.02;
  options.yaw_drift_deg_per_m = 0.1;
  ReferenceEstimator estimator(options);
  std::vector<Eigen::Isometry3d> keyframe_truth;
  std::int64_t t = 0;
  double before = 0, after = 0;
  std::size_t re_estimated = 0;
  auto fly = [&](double x, double y, double yaw) {
    const auto T = pose_at(x, y, yaw);
    const auto errors_before = keyframe_errors(estimator, keyframe_truth);
    const auto update = estimator.update(t += 66'666'667LL, T, Eigen::Vector3d::Zero());
    if (update.latest.keyframe) keyframe_truth.push_back(T);
    if (!update.loop_closure) return false;
    const auto errors_after = keyframe_errors(estimator, keyframe_truth);
    // The recognised keyframe: the last one before the first re-estimated one.
    const auto first = errors_after.find(update.changed.front().id);
    const Eigen::Vector3d anchor = std::prev(first)->second;
    for (const auto& state : update.changed) {
      if (state.id == update.latest.id) continue;
      before += (errors_before.at(state.id) - anchor).norm();
      after += (errors_after.at(state.id) - anchor).norm();
      ++re_estimated;
    }
    return true;
  };
  for (int i = 0; i <= 300; ++i) ASSERT_FALSE(fly(0.1 * i, 0, 0));  // 30 m east
  // Back west 1 m beside the way out: the camera sees the trunks' other side, no loop.
  for (int i = 0; i <= 300; ++i) ASSERT_FALSE(fly(30 - 0.1 * i, 1, M_PI)) << "at x " << 30 - 0.1 * i;
  bool closed = false;
  for (int i = 0; i <= 100 && !closed; ++i) closed = fly(0.1 * i, 1, 0);  // east again: the start seen again
  ASSERT_TRUE(closed);
  EXPECT_EQ(estimator.loop_closures(), 1u);
  EXPECT_GT(re_estimated, 50u);  // the whole loop, out and back
  EXPECT_LT(after, 0.5 * before) << "mean loop drift of re-estimated keyframes: " << before / re_estimated
                                 << " -> " << after / re_estimated << " m";
}

// Before the loop closes, the way out's keyframes are where the drifted estimate does
// not expect them: a SLAM cannot match their landmarks, so no covisibility edge joins
// the second pass to the first until place recognition does (the planner would otherwise
// plan in the first pass's submaps, off by the whole drift). After it, they are joined.
TEST(ReferenceEstimator, NoCovisibilityAcrossALoopBeforeItCloses) {
  ReferenceEstimatorOptions options = with_forward_camera();
  options.drift_fraction = 0.02;
  options.yaw_drift_deg_per_m = 0.1;
  options.loop_radius_m = 1.0;  // the loop closes only once the second pass is back on the first
  ReferenceEstimator estimator(options);
  std::uint64_t last_of_first_pass = 0;
  int edges_before = 0, edges_after = 0;
  bool closed = false;
  std::int64_t t = 0;
  auto fly = [&](double x, double y, double yaw, bool second_pass) {
    const auto update = estimator.update(t += 66'666'667LL, pose_at(x, y, yaw), Eigen::Vector3d::Zero());
    closed = closed || update.loop_closure;
    if (!second_pass && update.latest.keyframe) last_of_first_pass = update.latest.id;
    for (const auto& e : update.new_edges) {
      if (second_pass && std::min(e.from_id, e.to_id) <= last_of_first_pass)
        ++(closed ? edges_after : edges_before);
    }
  };
  for (int i = 0; i <= 300; ++i) fly(0.1 * i, 0, 0, false);         // 30 m east
  for (int i = 0; i <= 300; ++i) fly(30 - 0.1 * i, 3, M_PI, true);  // back west beside it
  for (int i = 0; i <= 30; ++i) fly(0, 3 - 0.1 * i, 0, true);       // across, turned east
  for (int i = 0; i <= 100; ++i) fly(0.1 * i, 0, 0, true);          // east again over the way out
  ASSERT_TRUE(closed);
  EXPECT_EQ(edges_before, 0);
  EXPECT_GT(edges_after, 0);
}

// Without a camera nothing can be compared: keyframes, but no covisibility edges; a
// camera set later (once it has arrived) gives edges from then on; an invalid one is refused.
TEST(ReferenceEstimator, CovisibilityNeedsTheCamera) {
  ReferenceEstimator estimator(ReferenceEstimatorOptions{});
  std::size_t edges = 0;
  for (int i = 0; i <= 30; ++i) {
    edges +=
        estimator.update(i * 66'666'667LL, pose_at(0.1 * i, 0, 0), Eigen::Vector3d::Zero()).new_edges.size();
  }
  EXPECT_GE(estimator.keyframes().size(), 3u);
  EXPECT_EQ(edges, 0u);
  EXPECT_THROW(estimator.set_camera({0, 640, 480, Eigen::Isometry3d::Identity()}), std::invalid_argument);
  estimator.set_camera(*with_forward_camera().camera);
  for (int i = 31; i <= 60; ++i) {
    edges +=
        estimator.update(i * 66'666'667LL, pose_at(0.1 * i, 0, 0), Eigen::Vector3d::Zero()).new_edges.size();
  }
  EXPECT_GE(edges, 2u);
}

TEST(ReferenceEstimator, SameSeedSameDrift) {
  ReferenceEstimatorOptions options;
  options.drift_fraction = 0.01;
  ReferenceEstimator a(options), b(options);
  for (int i = 0; i < 200; ++i) {
    const auto ua = a.update(i, pose_at(0.1 * i, 0, 0), Eigen::Vector3d::Zero());
    const auto ub = b.update(i, pose_at(0.1 * i, 0, 0), Eigen::Vector3d::Zero());
    ASSERT_TRUE(ua.latest.T_WS.isApprox(ub.latest.T_WS, 0));
  }
}

}  // namespace
}  // namespace canopy::estimator
