// The sliding window's optimisation on a synthetic window: exact IMU factors and
// projections, perturbed states and landmarks, recovered; the gauge holds the oldest
// keyframe's position and yaw, or the oldest pose-graph frame's, whose edge and IMU
// factor then hold the window.
#include "vio/sliding_window.hpp"

#include <gtest/gtest.h>

#include <random>

namespace canopy::estimator::vio {
namespace {

const Eigen::Vector3d kGravity(0, 0, -9.81);

struct Scene {
  Window window;
  WindowOptimisationOptions options;
  std::vector<Eigen::Isometry3d> true_poses;
  std::vector<Eigen::Vector3d> true_points;
};

// Four states 0.1 s apart flying at 1 m/s along x (camera looking along x), 60
// landmarks 3–8 m ahead seen by all, in stereo.
Scene make_scene() {
  Scene s;
  s.options.camera = {300, 300, 160, 120, 0.1, 320, 240};
  s.options.T_SC.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 60; ++k)
    s.true_points.emplace_back(5.5 + 2.5 * u(rng), 2.5 * u(rng), 1.5 + 1.2 * u(rng));
  for (int i = 0; i < 4; ++i) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(0.1 * i, 0, 1.5);
    s.true_poses.push_back(T);
    WindowState state;
    state.id = i + 1;
    state.stamp_ns = i * 100'000'000LL;
    state.keyframe = i == 0 || i == 2;
    state.set_T_WS(T);
    state.velocity() = Eigen::Vector3d(1, 0, 0);
    if (i > 0) {
      ImuPreintegration pre(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), ImuNoiseParameters{});
      for (int k = 0; k < 20; ++k)
        pre.integrate(Eigen::Vector3d::Zero(), -kGravity, 0.005);  // level, constant v
      state.from_previous = pre;
    }
    s.window.states.emplace(state.id, state);
  }
  for (std::size_t k = 0; k < s.true_points.size(); ++k) {
    Landmark l;
    l.id = k + 1;
    for (int c = 0; c < 3; ++c) l.p_W[c] = s.true_points[k][c];
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d p_C = (s.true_poses[i] * s.options.T_SC).inverse() * s.true_points[k];
      const Eigen::Vector2d uv = s.options.camera.project(p_C);
      const double u_right = s.options.camera.project(p_C - Eigen::Vector3d(0.1, 0, 0)).x();
      l.observations.push_back({static_cast<std::uint64_t>(i + 1), uv, u_right});
    }
    s.window.landmarks.emplace(l.id, l);
  }
  return s;
}

TEST(SlidingWindow, RecoversPerturbedStatesAndLandmarks) {
  Scene s = make_scene();
  s.options.max_iterations = 50;
  s.options.max_time_s = 0;
  std::mt19937_64 rng(9);
  std::normal_distribution<double> n(0.0, 1.0);
  for (auto& [id, state] : s.window.states) {
    if (id == 1) continue;
    Eigen::Isometry3d T = state.T_WS();
    T.translation() += 0.05 * Eigen::Vector3d(n(rng), n(rng), n(rng));
    T.linear() = T.linear() * Eigen::AngleAxisd(0.02, Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized());
    state.set_T_WS(T);
  }
  for (auto& [id, l] : s.window.landmarks) {
    for (double& c : l.p_W) c += 0.1 * n(rng);
  }
  const auto result = optimise_window(s.window, s.options);
  EXPECT_GT(result.residual_blocks, 400);
  EXPECT_LT(result.final_cost, 1e-6 * result.initial_cost);
  for (const auto& [id, state] : s.window.states) {
    const Eigen::Isometry3d error = s.true_poses[id - 1].inverse() * state.T_WS();
    EXPECT_LT(error.translation().norm(), 1e-3) << "state " << id;
    EXPECT_LT(Eigen::AngleAxisd(error.linear()).angle(), 1e-4) << "state " << id;
  }
  for (const auto& [id, l] : s.window.landmarks) {
    EXPECT_LT((l.position() - s.true_points[id - 1]).norm(), 5e-3) << "landmark " << id;
    for (const auto& o : l.observations) EXPECT_LT(reprojection_error_px(s.window, l, o, s.options), 1e-2);
  }
}

TEST(SlidingWindow, TheGaugeHoldsTheOldestKeyframesPositionAndYaw) {
  Scene s = make_scene();
  s.options.max_iterations = 50;
  s.options.max_time_s = 0;
  // Shift everything 1 m and 5° in yaw except the oldest keyframe: the optimum is the truth.
  for (auto& [id, state] : s.window.states) {
    if (id == 1) continue;
    Eigen::Isometry3d T = state.T_WS();
    T.translation() += Eigen::Vector3d(0.3, 0.2, 0);
    state.set_T_WS(Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ()) * T);
  }
  optimise_window(s.window, s.options);
  ASSERT_TRUE(s.window.gauge);
  EXPECT_EQ(s.window.gauge->first, 1u);
  const Eigen::Isometry3d first = s.window.states.at(1).T_WS();
  EXPECT_LT((first.translation() - s.true_poses[0].translation()).norm(), 1e-3);
  EXPECT_LT((s.window.states.at(4).T_WS().translation() - s.true_poses[3].translation()).norm(), 1e-2);
}

// The oldest keyframe leaves for the pose graph with an edge (exact co-observations) to
// the other keyframe and keeps its IMU factor to its successor: it is then the gauge, and
// the edge and the IMU chain each bring the window, shifted 0.3 m and 3° in yaw, back to
// the truth. Without either, the gauge is the window's oldest keyframe where it was
// shifted to, and the window stays there.
TEST(SlidingWindow, APoseGraphFrameIsTheGaugeAndItsEdgeAndImuFactorHoldTheWindowToIt) {
  struct Case {
    bool edge, imu;
  };
  for (const Case c : {Case{true, true}, Case{true, false}, Case{false, true}, Case{false, false}}) {
    SCOPED_TRACE(testing::Message() << "edge " << c.edge << ", IMU factor " << c.imu);
    Scene s = make_scene();
    s.options.max_iterations = 50;
    s.options.max_time_s = 0;
    std::vector<slam::CoObservation> shared;
    for (auto& [id, l] : s.window.landmarks) {
      const Observation& a = l.observations[0];  // state 1's
      const Observation& b = l.observations[2];  // state 3's
      shared.push_back({l.position(), a.uv, b.uv, a.right_u, b.right_u, 0.5});
      l.observations.erase(l.observations.begin());
    }
    slam::RelativePoseEdgeOptions every_landmark;  // exact pixels: no linearisation to fear
    every_landmark.max_relative_depth_sigma = 1e6;
    const auto edge = slam::marginalised_relative_pose(s.true_poses[0], s.true_poses[2], shared,
                                                       s.options.camera, s.options.T_SC, every_landmark);
    ASSERT_TRUE(edge.has_value());
    const bool kept = c.edge || c.imu;
    if (kept) s.window.pose_graph.emplace(1, s.window.states.at(1));
    if (c.edge) s.window.edges.push_back({1, 3, static_cast<std::uint32_t>(shared.size()), edge});
    s.window.states.erase(1);
    if (!c.imu) s.window.states.at(2).from_previous.reset();
    for (auto& [id, state] : s.window.states) {
      Eigen::Isometry3d T = state.T_WS();
      T.translation() += Eigen::Vector3d(0.3, 0.2, 0);
      state.set_T_WS(Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ()) * T);
    }
    for (auto& [id, l] : s.window.landmarks) {
      const Eigen::Vector3d p =
          Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ()) * (l.position() + Eigen::Vector3d(0.3, 0.2, 0));
      std::copy(p.data(), p.data() + 3, l.p_W);
    }
    optimise_window(s.window, s.options);
    ASSERT_TRUE(s.window.gauge);
    EXPECT_EQ(s.window.gauge->first, kept ? 1u : 3u);
    const double error_m =
        (s.window.states.at(4).T_WS().translation() - s.true_poses[3].translation()).norm();
    if (kept) {
      EXPECT_LT(error_m, 1e-2);
      EXPECT_LT((s.window.pose_graph.at(1).T_WS().translation() - s.true_poses[0].translation()).norm(),
                1e-3);
    } else {
      EXPECT_GT(error_m, 0.3);
    }
  }
}

}  // namespace
}  // namespace canopy::estimator::vio
