// Estimator benchmark (JSON lines), beside the paper's Table III (Jetson Orin NX:
// keypoint detection 13 ms, matching 39 ms, graph optimisation 52 ms):
//   vio, dataset sim: the 200 m simulated forest flight of the e2e test (640×480 at
//        15 Hz, 378 trees/ha): per-frame detect, match, optimise and total ms (means;
//        total p50/p90/max), and the ATE and drift of the same run;
//   vio, dataset euroc_v1_01_micro: the EuRoC slice through dataset.euroc's reader and
//        rectification (when ../shared/data is there);
//   vio_altitude: straight 40 s flights at 2 m/s at the missions' 320×240, at the missions'
//        1.5 m and at 4.5 m above the ground, forests 1–3, iteration-bounded (repeatable):
//        the end position's error in height and across, the first poses aligned. Height is
//        what loses a forest mission; a vehicle whose estimate sinks climbs.
#include <cstdio>
#include <filesystem>

#include "bench_statistics.hpp"
#include "canopy/dataset/euroc.hpp"
#include "canopy/eval/trajectory.hpp"
#include "simulated_sequence.hpp"
#include "vio_evaluation.hpp"

namespace {

using namespace canopy::estimator::vio;
using canopy::bench::percentile;

void print_simulated() {
  test::SequenceOptions so;
  so.duration_s = 85;
  const test::SimulatedSequence sequence(so);
  const test::VioRun r = test::run_vio(sequence, test::options_for(sequence));
  std::printf(
      "{\"bench\":\"vio\",\"dataset\":\"sim\",\"width\":%d,\"height\":%d,\"rate_hz\":%.0f,\"frames\":%d,"
      "\"lost\":%d,\"detect_ms\":%.2f,\"match_ms\":%.2f,\"optimise_ms\":%.2f,\"total_ms\":%.2f,"
      "\"total_ms_p50\":%.2f,\"total_ms_p90\":%.2f,\"total_ms_max\":%.2f,\"distance_m\":%.1f,\"ate_m\":%.4f,"
      "\"drift_pct\":%.3f}\n",
      so.width, so.height, so.camera_rate_hz, r.frames, r.lost, r.mean_detect_ms, r.mean_match_ms,
      r.mean_optimise_ms, r.mean_total_ms, percentile(r.total_ms, 0.5), percentile(r.total_ms, 0.9),
      percentile(r.total_ms, 1.0), r.distance_m, r.ate_m, r.drift_pct);
}

void print_altitude() {
  for (const double altitude_m : {1.5, 4.5}) {
    for (std::uint64_t forest = 1; forest <= 3; ++forest) {
      test::SequenceOptions so = test::mission_camera_options(40, forest);
      so.path = test::SequencePath::straight;
      so.speed_mps = 2.0;
      so.altitude_m = altitude_m;
      const test::SimulatedSequence sequence(so);
      VioOptions options = test::options_for(sequence);
      options.max_optimisation_time_s = 0;
      const test::VioRun r = test::run_vio(sequence, options);
      std::printf(
          "{\"bench\":\"vio_altitude\",\"altitude_m\":%.1f,\"forest_seed\":%llu,\"width\":%d,\"height\":%d,"
          "\"distance_m\":%.1f,\"height_error_m\":%.3f,\"horizontal_error_m\":%.3f,\"ate_m\":%.3f,"
          "\"lost\":%d}\n",
          altitude_m, static_cast<unsigned long long>(forest), so.width, so.height, r.distance_m,
          r.end_error_m.z(), r.end_error_m.head<2>().norm(), r.ate_m, r.lost);
    }
  }
}

void print_euroc_slice() {
  namespace fs = std::filesystem;
  const fs::path slice = fs::path(CANOPY_SOURCE_DIR) / "../shared/data/euroc_v1_01_micro";
  if (!fs::exists(slice / "mav0")) {
    std::fprintf(stderr, "vio_bench: %s not found: no EuRoC line\n", slice.c_str());
    return;
  }
  const test::EurocRun run =
      test::run_euroc((slice / "mav0").string(), (slice / "gt_V1_01_easy_vicon2gt_openvins.csv").string());
  std::vector<double> detect, match, optimise, total;
  canopy::eval::Trajectory truth, estimate;
  for (std::size_t i = 0; i < run.updates.size(); ++i) {
    const VioUpdate& u = run.updates[i];
    detect.push_back(u.timings.detect_ms);
    match.push_back(u.timings.match_ms);
    optimise.push_back(u.timings.optimise_ms);
    total.push_back(u.timings.total_ms);
    estimate.stamps.push_back(static_cast<double>(run.stamps[i]) * 1e-9);
    estimate.positions.push_back(u.latest.T_WS.translation());
    estimate.orientations.emplace_back(u.latest.T_WS.linear());
  }
  const auto& seq = run.sequence;
  const int w = seq.calibration.cam0.width, h = seq.calibration.cam0.height;
  for (const auto& g : seq.ground_truth) {
    truth.stamps.push_back(static_cast<double>(g.stamp_ns) * 1e-9);
    truth.positions.push_back(g.position);
    truth.orientations.push_back(g.orientation);
  }
  const auto ate = canopy::eval::absolute_position_error(truth, estimate, canopy::eval::Alignment::se3, 0.01);
  auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (const double x : v) s += x;
    return v.empty() ? 0.0 : s / static_cast<double>(v.size());
  };
  std::printf(
      "{\"bench\":\"vio\",\"dataset\":\"euroc_v1_01_micro\",\"width\":%d,\"height\":%d,\"frames\":%zu,"
      "\"detect_ms\":%.2f,\"match_ms\":%.2f,\"optimise_ms\":%.2f,\"total_ms\":%.2f,\"total_ms_p50\":%.2f,"
      "\"ate_m\":%.5f,\"ate_pairs\":%zu}\n",
      w, h, total.size(), mean(detect), mean(match), mean(optimise), mean(total), percentile(total, 0.5),
      ate.rmse, ate.n);
}

}  // namespace

int main() {
  print_euroc_slice();
  print_simulated();
  print_altitude();
}
