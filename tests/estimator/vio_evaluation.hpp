// Runs the estimator over a simulated sequence and measures it against the truth: ATE
// (SE(3)-aligned RMSE over the frames as estimated online, and over the keyframes as
// last estimated — what loop closures correct), drift (end position error with the
// first pose aligned, per distance flown) and per-stage frame timings.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "canopy/dataset/euroc.hpp"
#include "canopy/estimator/slam/slam_backend.hpp"
#include "canopy/estimator/vio/visual_inertial_odometry.hpp"
#include "simulated_sequence.hpp"

namespace canopy::estimator::vio::test {

struct VioRun {
  double distance_m = 0, ate_m = 0, keyframe_ate_m = 0, drift_pct = 0;
  // The last estimate minus the truth, the first poses aligned (drift_pct is its norm).
  Eigen::Vector3d end_error_m = Eigen::Vector3d::Zero();
  VioState latest;  // the last update's
  int loops = 0;    // accepted, with a SlamBackend
  int merges = 0;   // pose-graph solutions merged
  int frames = 0, lost = 0;
  double mean_detect_ms = 0, mean_match_ms = 0, mean_optimise_ms = 0, mean_total_ms = 0;
  std::vector<double> total_ms;  // per frame
  VioCounters counters;
  // With a SlamBackend: the loop-closing stage times of each keyframe handed to it, the
  // time each frame spent in it [ms], and the accepted closures.
  std::vector<slam::LoopClosingTimings> loop_timings;
  std::vector<double> slam_ms;
  std::vector<slam::LoopClosure> closures;
  std::map<std::uint64_t, std::int64_t> keyframe_stamps_ns;  // of every keyframe, by id
};

// The estimator's options for the sequence's camera, mount and IMU noise (the rest default).
VioOptions options_for(const SimulatedSequence& sequence);

// With `slam`, every update goes through it (estimator.vislam's mode slam), and every
// pose graph it hands out is solved with `pose_graph` and merged at the next frame.
VioRun run_vio(const SimulatedSequence& sequence, const VioOptions& options,
               slam::SlamBackend* slam = nullptr, const slam::PoseGraphOptions& pose_graph = {});

// The estimator over an EuRoC folder, rectified as dataset.euroc does, with its
// calibration's T_SC and IMU noise: every update with its frame's stamp.
struct EurocRun {
  std::vector<VioUpdate> updates;
  std::vector<std::int64_t> stamps;
  dataset::EurocSequence sequence;
  VioCounters counters;
};
EurocRun run_euroc(const std::string& mav0, const std::string& ground_truth_csv);

// The ground-truth state nearest in time to `stamp_ns`.
const dataset::EurocGroundTruth& nearest_ground_truth(
    const std::vector<dataset::EurocGroundTruth>& ground_truth, std::int64_t stamp_ns);

}  // namespace canopy::estimator::vio::test
