// Anchoring benchmark (JSON lines): deforming a 500-state trajectory tied to 200
// estimator states after an update that moved all of them, µs per update (p50, p99),
// for S = 1, 2, 4, 8 and each strategy. Paper (Table III): 0.19 ms on a Jetson Orin NX.
#include <chrono>
#include <cstdio>
#include <random>
#include <string>

#include "bench_statistics.hpp"
#include "canopy/anchor/trajectory_anchor.hpp"

namespace {

using namespace canopy::anchor;

Eigen::Isometry3d pose(double x, double y, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, 1.5);
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

void run(Strategy strategy, int neighbours) {
  constexpr int kStates = 500, kAnchors = 200;
  std::vector<EstimatedState> estimates;
  for (int k = 0; k < kAnchors; ++k)
    estimates.push_back({static_cast<std::uint64_t>(k), pose(0.5 * k, std::sin(0.05 * k), 0.02 * k), true});
  EstimatorStates states;
  states.update(estimates);
  std::vector<ReferenceState> trajectory;
  for (int j = 0; j < kStates; ++j) {
    ReferenceState r;
    r.t = 0.05 * j;
    r.position = Eigen::Vector3d(0.2 * j, std::sin(0.02 * j) + 0.3, 1.6);
    r.velocity = Eigen::Vector3d(3, 0, 0);
    trajectory.push_back(r);
  }
  AnchorOptions options;
  options.strategy = strategy;
  options.neighbours = neighbours;
  auto anchor = make_anchor(options);
  anchor->set_trajectory(trajectory, states, {});
  std::vector<std::uint64_t> ids;
  for (const auto& e : estimates) ids.push_back(e.id);
  std::mt19937_64 rng(1);
  std::normal_distribution<double> noise(0, 0.02);
  const std::vector<EstimatedState> planned = estimates;
  std::vector<double> us;
  for (int iteration = 0; iteration < 2000; ++iteration) {
    // A re-estimation: every state moved by a few centimetres and about a degree.
    for (std::size_t k = 0; k < estimates.size(); ++k)
      estimates[k].T_WS = pose(noise(rng), noise(rng), 2 * noise(rng)) * planned[k].T_WS;
    states.update(estimates);
    const auto start = std::chrono::steady_clock::now();
    anchor->update(states, ids);
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count());
  }
  std::printf(
      "{\"bench\":\"anchoring\",\"strategy\":\"%s\",\"states\":%d,\"anchors\":%d,\"S\":%d,\"p50_us\":%.2f,"
      "\"p99_us\":%.2f}\n",
      std::string(canopy::name_of(strategy)).c_str(), kStates, kAnchors, neighbours,
      canopy::bench::percentile(us, 0.5), canopy::bench::percentile(us, 0.99));
}

}  // namespace

int main() {
  for (const int s : {1, 2, 4, 8}) run(Strategy::elastic, s);
  run(Strategy::rigid, 4);
}
