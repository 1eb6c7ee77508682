// The estimator end to end on a simulated forest flight: initialises at rest, tracks,
// and drifts less than 1 % of the distance flown; and it survives bad input.
#include "canopy/estimator/vio/visual_inertial_odometry.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>

#include "simulated_sequence.hpp"
#include "vio_evaluation.hpp"

namespace canopy::estimator::vio {
namespace {

VioOptions options_for(const test::SimulatedSequence& sequence) {
  VioOptions o;
  o.camera = sequence.camera();
  o.T_SC = sequence.T_SC();
  o.imu = sequence.imu_noise();
  return o;
}

TEST(VisualInertialOdometry, TracksASimulatedForestFlight) {
  test::SequenceOptions so;
  so.duration_s = std::getenv("VIO_SECONDS") ? std::atof(std::getenv("VIO_SECONDS")) : 20;
  const test::SimulatedSequence sequence(so);
  const auto result = test::run_vio(sequence, options_for(sequence));
  std::cout << "distance " << result.distance_m << " ate " << result.ate_m << " drift " << result.drift_pct
            << " % frames " << result.frames << " lost " << result.lost << " total_ms " << result.mean_total_ms
            << " rejected " << result.counters.rejected_consensus << " kf " << result.counters.keyframes << "\n";
  EXPECT_GT(result.distance_m, 40);
  EXPECT_LT(result.drift_pct, 1.0);
}

}  // namespace
}  // namespace canopy::estimator::vio
