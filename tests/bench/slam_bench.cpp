// SLAM benchmark (one JSON line): estimator.vislam's mode slam against its mode vio on the
// simulated figure-eight of the e2e test (two laps, 320 x 240 at 15 Hz, 378 trees/ha):
// keyframes, place-recognition p95 per keyframe, verification per verified candidate,
// loops (false: the verified relative pose is not the true one, the loop closer test's
// criterion), keyframe ATE of both modes, and the per-frame mean with and without SLAM.
// Goals (issue 18): query p95 <= 2 ms at up to 1000 keyframes, verification <= 5 ms,
// per-frame mean with SLAM <= 1.15 x VIO's.
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numeric>
#include <vector>

#include "bench_statistics.hpp"
#include "canopy/estimator/slam/slam_backend.hpp"
#include "simulated_sequence.hpp"
#include "vio_evaluation.hpp"

namespace {

using namespace canopy::estimator;
using canopy::bench::percentile;

double mean(const std::vector<double>& values) {
  return values.empty()
             ? 0.0
             : std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

// Accepted closures whose verified relative camera pose is off the true one by more than
// 0.3 m or 3 degrees: a wrong place, not an imprecise pose.
int false_loops(const vio::test::VioRun& run, const vio::test::SimulatedSequence& sequence) {
  const auto T_WC = [&](std::uint64_t keyframe) {
    return sequence.T_WS(static_cast<double>(run.keyframe_stamps_ns.at(keyframe)) * 1e-9) * sequence.T_SC();
  };
  int wrong = 0;
  for (const slam::LoopClosure& c : run.closures) {
    const Eigen::Isometry3d error =
        (T_WC(c.revisited).inverse() * T_WC(c.current)).inverse() * c.verification.T_ColdCnew;
    const double error_deg = Eigen::AngleAxisd(error.linear()).angle() * 180 / M_PI;
    wrong += error.translation().norm() > 0.3 || error_deg > 3.0;
  }
  return wrong;
}

}  // namespace

int main() {
  const vio::test::SimulatedSequence sequence(vio::test::mission_camera_options(95));
  vio::VioOptions options = vio::test::options_for(sequence);
  options.max_optimisation_time_s = 0;  // iterations only: the same runs under any load
  const vio::test::VioRun vio = vio::test::run_vio(sequence, options);
  slam::SlamBackend backend({}, slam::Vocabulary::load(CANOPY_DEFAULT_VOCABULARY), options.camera,
                            options.T_SC);
  const vio::test::VioRun slam = vio::test::run_vio(sequence, options, &backend);

  std::vector<double> query_ms, per_frame_ms;
  double verification_ms = 0;
  for (const slam::LoopClosingTimings& t : slam.loop_timings) {
    query_ms.push_back(t.recognition_ms);
    verification_ms += t.verification_ms;
  }
  for (std::size_t f = 0; f < slam.total_ms.size(); ++f)
    per_frame_ms.push_back(slam.total_ms[f] + slam.slam_ms[f]);
  const auto verifications = backend.loop_closer().counters().verifications;
  const double vio_total_ms = mean(vio.total_ms), slam_total_ms = mean(per_frame_ms);
  std::printf(
      "{\"bench\":\"slam\",\"dataset\":\"sim\",\"keyframes\":%zu,\"query_p95_ms\":%.3f,\"query_max_ms\":%.3f,"
      "\"verifications\":%llu,\"verify_mean_ms\":%.3f,\"loops\":%d,\"false_loops\":%d,\"ate_vio_m\":%.4f,"
      "\"ate_slam_m\":%.4f,\"total_ms\":%.2f,\"vio_total_ms\":%.2f,\"total_ratio\":%.3f,\"distance_m\":%.1f}"
      "\n",
      slam.loop_timings.size(), percentile(query_ms, 0.95), percentile(query_ms, 1.0),
      static_cast<unsigned long long>(verifications),
      verifications > 0 ? verification_ms / static_cast<double>(verifications) : 0.0, slam.loops,
      false_loops(slam, sequence), vio.keyframe_ate_m, slam.keyframe_ate_m, slam_total_ms, vio_total_ms,
      vio_total_ms > 0 ? slam_total_ms / vio_total_ms : 0.0, slam.distance_m);
}
