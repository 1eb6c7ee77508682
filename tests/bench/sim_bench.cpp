// Simulator benchmarks (JSON lines):
//   sim_render: one stereo pair + ground-truth depth at 640×480 from a hovering pose
//               in the default forest, median of N renders, on one thread and on two.
//   sim_rtf:    simulated seconds per wall second of the simulator alone (physics,
//               IMU, truth; no camera consumer, so no frame is rendered).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "bench_statistics.hpp"
#include "canopy/sim/simulator.hpp"

int main(int argc, char** argv) {
  const int renders = argc > 1 ? std::max(1, std::atoi(argv[1])) : 15;
  using clock = std::chrono::steady_clock;
  canopy::sim::SimulatorOptions options;
  canopy::sim::Simulator simulator(options);
  // One thread (both views in turn), then two (the right view beside the left).
  for (const int threads : {1, 2}) {
    options.render.threads = threads;
    std::vector<double> ms;
    for (int i = 0; i < renders; ++i) {
      Eigen::Isometry3d T_WS = Eigen::Isometry3d::Identity();
      T_WS.linear() = Eigen::AngleAxisd(0.3 * i, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      T_WS.translation() = Eigen::Vector3d(0, 0, 1.5);
      const auto start = clock::now();
      const auto images =
          canopy::sim::render_stereo(simulator.world(), options.camera, T_WS, options.render, i);
      ms.push_back(std::chrono::duration<double, std::milli>(clock::now() - start).count());
      if (images.left.empty()) return 1;
    }
    std::printf(
        "{\"bench\":\"sim_render\",\"width\":%d,\"height\":%d,\"threads\":%d,\"samples\":%d,\"p50_ms\":%.3f,"
        "\"min_ms\":%.3f}\n",
        options.camera.camera.width, options.camera.camera.height, threads, renders,
        canopy::bench::percentile(ms, 0.5), *std::min_element(ms.begin(), ms.end()));
  }
  // Sim alone: advance event by event for 60 s of sim time (hover).
  const auto start = clock::now();
  std::int64_t events = 0;
  while (simulator.next_event_ns() <= 60'000'000'000LL) {
    simulator.advance_to(simulator.next_event_ns());
    ++events;
  }
  const double wall = std::chrono::duration<double>(clock::now() - start).count();
  std::printf("{\"bench\":\"sim_rtf\",\"sim_s\":60,\"wall_s\":%.4f,\"events\":%lld,\"rtf\":%.1f}\n", wall,
              static_cast<long long>(events), 60.0 / wall);
  return 0;
}
