// Runs the estimator over a simulated sequence and measures it against the truth: ATE
// (SE(3)-aligned RMSE over the frames), drift (end position error with the first pose
// aligned, per distance flown) and per-stage frame timings.
#pragma once

#include <vector>

#include "canopy/estimator/vio/visual_inertial_odometry.hpp"
#include "simulated_sequence.hpp"

namespace canopy::estimator::vio::test {

struct VioRun {
  double distance_m = 0, ate_m = 0, drift_pct = 0;
  int frames = 0, lost = 0;
  double mean_detect_ms = 0, mean_match_ms = 0, mean_optimise_ms = 0, mean_total_ms = 0;
  std::vector<double> total_ms;  // per frame
  VioCounters counters;
};

VioRun run_vio(const SimulatedSequence& sequence, const VioOptions& options);

}  // namespace canopy::estimator::vio::test
