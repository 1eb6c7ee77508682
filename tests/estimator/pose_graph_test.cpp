#include "canopy/estimator/slam/pose_graph.hpp"

#include "canopy/estimator/slam/loop_correction.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <random>

namespace canopy::estimator::slam {
namespace {

Eigen::Isometry3d pose(double x, double y, double z, double yaw, double roll = 0, double pitch = 0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() =
      (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
          .matrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

double yaw_of(const Eigen::Isometry3d& T) { return std::atan2(T.linear()(1, 0), T.linear()(0, 0)); }

// A square loop of `n` keyframes per side (1 m apart, tilted a little as a flying drone
// is), its odometry drifting in yaw and scale; the last keyframe revisits the first.
struct Square {
  std::vector<Eigen::Isometry3d> truth;
  PoseGraph graph;  // nodes at the drifted estimate, odometry edges, one loop to the truth
};

Square square(int per_side, double yaw_drift_per_step, double scale) {
  Square s;
  const int n = 4 * per_side;
  for (int k = 0; k <= n; ++k) {
    const int side = std::min(k / per_side, 3);
    const double along = k - side * per_side;
    const double corners[4][2] = {{0, 0}, {per_side, 0}, {per_side, per_side}, {0, per_side}};
    const double dirs[4][2] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
    const double x = corners[side][0] + dirs[side][0] * along, y = corners[side][1] + dirs[side][1] * along;
    s.truth.push_back(pose(x, y, 2 + 0.1 * std::sin(k), side * M_PI / 2, 0.05 * std::sin(k), 0.04));
  }
  Eigen::Isometry3d estimate = s.truth.front();
  s.graph.nodes.push_back({0, estimate});
  for (int k = 1; k <= n; ++k) {
    Eigen::Isometry3d step = s.truth[k - 1].inverse() * s.truth[k];
    step.translation() *= scale;
    const Eigen::Isometry3d drift = pose(0, 0, 0, yaw_drift_per_step);
    // Drift about W's z: the estimate turns, roll and pitch stay gravity's.
    estimate = drift * estimate * step;
    s.graph.nodes.push_back({static_cast<std::uint64_t>(k), estimate});
    s.graph.edges.push_back({static_cast<std::uint64_t>(k - 1), static_cast<std::uint64_t>(k),
                             s.graph.nodes[k - 1].T_WS.inverse() * estimate});
  }
  s.graph.edges.push_back(
      {0, static_cast<std::uint64_t>(n), s.truth.front().inverse() * s.truth.back(), 0.02, 0.002, true});
  return s;
}

double position_rmse(const std::vector<Eigen::Isometry3d>& a, const std::vector<Eigen::Isometry3d>& b) {
  double sum = 0;
  for (std::size_t k = 0; k < a.size(); ++k) sum += (a[k].translation() - b[k].translation()).squaredNorm();
  return std::sqrt(sum / static_cast<double>(a.size()));
}

TEST(PoseGraph, ALoopTakesTheDriftOutOfTheChain) {
  const Square s = square(10, 0.002, 1.01);
  std::vector<Eigen::Isometry3d> before;
  for (const auto& n : s.graph.nodes) before.push_back(n.T_WS);
  const PoseGraphSolution solution = optimise_pose_graph(s.graph, {});
  ASSERT_TRUE(solution.accepted) << solution.refusal;
  // The closed-form correction the loop closer applies first, for comparison.
  const LoopCorrection closed_form = correct_loop(before, s.truth.back(), {});
  ASSERT_TRUE(closed_form.accepted) << closed_form.refusal;
  const double rmse_before = position_rmse(before, s.truth),
               rmse_after = position_rmse(solution.T_WS, s.truth);
  const double rmse_closed_form = position_rmse(closed_form.chain, s.truth);
  std::cout << "position RMSE " << rmse_before << " m -> " << rmse_after << " m (closed form "
            << rmse_closed_form << " m), " << solution.iterations << " iterations, worst loop chi2 "
            << solution.worst_loop_chi2 << "\n";
  EXPECT_LT(rmse_after, 0.5 * rmse_before);
  EXPECT_LT(solution.final_cost, solution.initial_cost);
  // The loop's end lands where the loop measured it; the gauge did not move.
  EXPECT_LT((solution.T_WS.back().translation() - s.truth.back().translation()).norm(), 0.05);
  EXPECT_LT(std::abs(std::remainder(yaw_of(solution.T_WS.back()) - yaw_of(s.truth.back()), 2 * M_PI)), 0.01);
  EXPECT_TRUE(solution.T_WS.front().isApprox(s.graph.nodes.front().T_WS, 1e-12));
}

TEST(PoseGraph, RollAndPitchStayTheEstimates) {
  const Square s = square(5, 0.003, 1.0);
  const PoseGraphSolution solution = optimise_pose_graph(s.graph, {});
  ASSERT_TRUE(solution.accepted) << solution.refusal;
  for (std::size_t k = 0; k < s.graph.nodes.size(); ++k) {
    // Gravity's direction in the body frame is what roll and pitch are.
    const Eigen::Vector3d before = s.graph.nodes[k].T_WS.linear().transpose() * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d after = solution.T_WS[k].linear().transpose() * Eigen::Vector3d::UnitZ();
    EXPECT_LT((before - after).norm(), 1e-9) << "keyframe " << k;
  }
}

TEST(PoseGraph, AConsistentGraphStaysWhereItIs) {
  const Square s = square(5, 0, 1.0);
  const PoseGraphSolution solution = optimise_pose_graph(s.graph, {});
  ASSERT_TRUE(solution.accepted) << solution.refusal;
  EXPECT_LT(solution.initial_cost, 1e-12);
  for (std::size_t k = 0; k < s.truth.size(); ++k)
    EXPECT_LT((solution.T_WS[k].translation() - s.truth[k].translation()).norm(), 1e-6);
}

TEST(PoseGraph, HeadingsAcrossPlusMinusPiAreNotWrappedAway) {
  // The square's third side flies at 180°, where atan2's headings jump from +π to −π.
  const Square s = square(5, 0.003, 1.0);
  const PoseGraphSolution solution = optimise_pose_graph(s.graph, {});
  ASSERT_TRUE(solution.accepted) << solution.refusal;
  for (std::size_t k = 1; k < solution.T_WS.size(); ++k) {
    const double step =
        std::abs(std::remainder(yaw_of(solution.T_WS[k]) - yaw_of(solution.T_WS[k - 1]), 2 * M_PI));
    EXPECT_LT(step, M_PI / 2 + 0.1) << "keyframe " << k;
  }
  EXPECT_LT(std::abs(std::remainder(yaw_of(solution.T_WS.back()) - yaw_of(s.truth.back()), 2 * M_PI)), 0.01);
}

TEST(PoseGraph, ALoopThatContradictsTheOdometryIsRefused) {
  Square s = square(5, 0, 1.0);
  // 3 m and 20° off after 20 m of exact odometry: no drift explains it.
  s.graph.edges.back().T_AB = s.graph.edges.back().T_AB * pose(3, 0, 0, 0.35);
  PoseGraphOptions options;
  options.odometry_position_sigma_per_sqrt_m = 0.01;
  options.odometry_yaw_sigma_deg_per_sqrt_m = 0.05;
  const PoseGraphSolution solution = optimise_pose_graph(s.graph, options);
  EXPECT_FALSE(solution.accepted);
  EXPECT_EQ(solution.worst_loop_from, 0u);
  EXPECT_EQ(solution.worst_loop_to, 20u);
  EXPECT_GT(solution.worst_loop_chi2, options.max_loop_chi2);
  EXPECT_NE(solution.refusal.find("does not fit the graph"), std::string::npos) << solution.refusal;
  EXPECT_TRUE(solution.T_WS.empty());
}

TEST(PoseGraph, WeightingTheLoopUpFirstGivesTheSameSolution) {
  const Square s = square(10, 0.002, 1.01);
  PoseGraphOptions direct;
  direct.weighted_up_iterations = 0;
  const PoseGraphSolution a = optimise_pose_graph(s.graph, {}), b = optimise_pose_graph(s.graph, direct);
  ASSERT_TRUE(a.accepted && b.accepted);
  EXPECT_LT(position_rmse(a.T_WS, b.T_WS), 1e-3);
}

TEST(PoseGraph, BadGraphsAndOptionsAreErrors) {
  PoseGraph graph;
  graph.nodes = {{2, Eigen::Isometry3d::Identity()}, {1, Eigen::Isometry3d::Identity()}};
  EXPECT_THROW(optimise_pose_graph(graph, {}), std::invalid_argument);
  graph.nodes = {{1, Eigen::Isometry3d::Identity()}, {2, Eigen::Isometry3d::Identity()}};
  graph.edges = {{1, 3, Eigen::Isometry3d::Identity()}};
  EXPECT_THROW(optimise_pose_graph(graph, {}), std::invalid_argument);
  PoseGraphOptions options;
  options.loop_weight_up = 0.5;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("loop_weight_up"), std::string::npos) << error;
  EXPECT_THROW(optimise_pose_graph({}, options), std::invalid_argument);
  // Nothing to optimise is no error.
  const PoseGraphSolution empty = optimise_pose_graph({}, {});
  EXPECT_TRUE(empty.accepted);
}

}  // namespace
}  // namespace canopy::estimator::slam
