// Background pose-graph benchmark (one JSON line), issue 19's goals:
// - a solve of 1000 keyframes on one core <= 300 ms: a lawnmower of 1000 keyframes 0.5 m
//   apart (the default mission's spacing), its odometry drifting in heading and scale, a
//   loop wherever a pass comes back beside the one before (every 8th keyframe of a pass);
//   the median of 5 solves;
// - the realtime path unharmed: estimator.vislam's mean per-frame time over a 20 s
//   simulated flight while that solve runs again and again on another thread, against
//   the same flight without (<= 1.3 x).
#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <thread>
#include <vector>

#include "bench_statistics.hpp"
#include "canopy/estimator/slam/pose_graph.hpp"
#include "simulated_sequence.hpp"
#include "vio_evaluation.hpp"

namespace {

using namespace canopy::estimator;

Eigen::Isometry3d planar(double x, double y, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).matrix();
  T.translation() = Eigen::Vector3d(x, y, 2);
  return T;
}

// Passes of `per_pass` keyframes along x, 1.5 m apart in y, flown back and forth.
slam::PoseGraph lawnmower(int keyframes, int per_pass) {
  std::vector<Eigen::Isometry3d> truth;
  for (int k = 0; k < keyframes; ++k) {
    const int pass = k / per_pass, along = k % per_pass;
    const bool back = pass % 2 == 1;
    truth.push_back(planar(0.5 * (back ? per_pass - 1 - along : along), 1.5 * pass, back ? M_PI : 0));
  }
  slam::PoseGraph graph;
  Eigen::Isometry3d estimate = truth.front();
  graph.nodes.push_back({0, estimate});
  for (int k = 1; k < keyframes; ++k) {
    Eigen::Isometry3d step = truth[k - 1].inverse() * truth[k];
    step.translation() *= 1.005;
    estimate = planar(0, 0, 0.0005) * estimate * step;
    estimate.translation().z() = 2;
    graph.nodes.push_back({static_cast<std::uint64_t>(k), estimate});
    graph.edges.push_back({static_cast<std::uint64_t>(k - 1), static_cast<std::uint64_t>(k),
                           graph.nodes[k - 1].T_WS.inverse() * estimate});
  }
  // Beside the previous pass: the keyframe there nearest along x.
  for (int k = per_pass; k < keyframes; k += 8) {
    const int pass = k / per_pass, along = k % per_pass;
    const int beside = (pass - 1) * per_pass + (per_pass - 1 - along);
    graph.edges.push_back({static_cast<std::uint64_t>(beside), static_cast<std::uint64_t>(k),
                           truth[beside].inverse() * truth[k], 0.03, 0.003, true});
  }
  return graph;
}

}  // namespace

int main() {
  const int keyframes = 1000;
  const slam::PoseGraph graph = lawnmower(keyframes, 60);
  const slam::PoseGraphOptions options;
  std::vector<double> solve_ms;
  slam::PoseGraphSolution solution;
  for (int run = 0; run < 5; ++run) {
    const auto began = std::chrono::steady_clock::now();
    solution = slam::optimise_pose_graph(graph, options);
    solve_ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - began).count());
  }
  const std::size_t loops =
      std::count_if(graph.edges.begin(), graph.edges.end(), [](const auto& e) { return e.loop; });

  const vio::test::SimulatedSequence sequence(vio::test::mission_camera_options(20));
  vio::VioOptions vio_options = vio::test::options_for(sequence);
  vio_options.max_optimisation_time_s = 0;  // iterations only: the same work in both runs
  const vio::test::VioRun alone = vio::test::run_vio(sequence, vio_options);
  std::atomic<bool> flying{true};
  int background_solves = 0;
  std::thread background([&] {
    while (flying) {
      slam::optimise_pose_graph(graph, options);
      ++background_solves;
    }
  });
  const vio::test::VioRun beside = vio::test::run_vio(sequence, vio_options);
  flying = false;
  background.join();
  const auto mean = [](const std::vector<double>& v) {
    return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  };
  const double alone_ms = mean(alone.total_ms), beside_ms = mean(beside.total_ms);
  std::printf(
      "{\"bench\":\"pose_graph\",\"keyframes\":%d,\"loops\":%zu,\"solve_ms\":%.2f,\"solve_max_ms\":%.2f,"
      "\"iterations\":%d,\"accepted\":%s,\"frame_ms\":%.2f,\"frame_ms_during_solves\":%.2f,"
      "\"frame_ratio_during_solves\":%.3f,\"background_solves\":%d,\"hardware_threads\":%u}\n",
      keyframes, loops, canopy::bench::percentile(solve_ms, 0.5), canopy::bench::percentile(solve_ms, 1.0),
      solution.iterations, solution.accepted ? "true" : "false", alone_ms, beside_ms,
      alone_ms > 0 ? beside_ms / alone_ms : 0.0, background_solves, std::thread::hardware_concurrency());
}
