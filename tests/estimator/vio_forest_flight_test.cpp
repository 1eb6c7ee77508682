// The estimator over a 200 m simulated flight through a 378 trees/ha forest, 640×480 at
// 15 Hz: drift below 1 % of the distance flown (the paper's OKVIS2 in real forests:
// < 0.5 %), with the ATE reported.
#include <gtest/gtest.h>

#include "simulated_sequence.hpp"
#include "vio_evaluation.hpp"

namespace canopy::estimator::vio {
namespace {

TEST(VisualInertialOdometry, DriftsLessThanOnePercentOver200MetresOfForest) {
  test::SequenceOptions so;
  so.duration_s = 85;  // 2.5 m/s after the start: a little over 200 m
  const test::SimulatedSequence sequence(so);
  const auto run = test::run_vio(sequence, test::options_for(sequence));
  RecordProperty("distance_m", std::to_string(run.distance_m));
  RecordProperty("ate_m", std::to_string(run.ate_m));
  RecordProperty("drift_pct", std::to_string(run.drift_pct));
  RecordProperty("total_ms", std::to_string(run.mean_total_ms));
  EXPECT_GT(run.distance_m, 200);
  EXPECT_LT(run.drift_pct, 1.0);
  EXPECT_LT(run.ate_m, 0.01 * run.distance_m);
  EXPECT_LT(run.lost, run.frames / 50);
}

}  // namespace
}  // namespace canopy::estimator::vio
