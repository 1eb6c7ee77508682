// estimator.vislam's mode slam against its mode vio on the simulated figure-eight (two
// laps, 320 x 240 at 15 Hz): the loops of the second lap take the drift out of the
// keyframes (issue 18: keyframe ATE with SLAM at most 0.6 x without; the paper's Table II:
// 0.56 and 0.40), with the same odometry underneath, and the pose graph solved after the
// loops is merged.
#include "canopy/estimator/slam/slam_backend.hpp"

#include <gtest/gtest.h>

#include <iostream>

#include "simulated_sequence.hpp"
#include "vio_evaluation.hpp"

namespace canopy::estimator::slam {
namespace {

TEST(SlamBackend, LoopsOnTheFigureEightTakeTheDriftOutOfTheKeyframes) {
  const vio::test::SimulatedSequence sequence(vio::test::mission_camera_options(95));  // two laps and a bit
  vio::VioOptions options = vio::test::options_for(sequence);
  options.max_optimisation_time_s = 0;  // iterations only: the same run under any load
  const vio::test::VioRun vio = vio::test::run_vio(sequence, options);
  SlamBackend backend({}, Vocabulary::load(CANOPY_DEFAULT_VOCABULARY), options.camera, options.T_SC);
  const vio::test::VioRun slam = vio::test::run_vio(sequence, options, &backend);
  const LoopCloserCounters& c = backend.loop_closer().counters();
  std::cout << slam.distance_m << " m; keyframe ATE vio " << vio.keyframe_ate_m << " m, slam "
            << slam.keyframe_ate_m << " m; frame ATE (online) vio " << vio.ate_m << " m, slam " << slam.ate_m
            << " m; " << c.queries << " keyframes queried, " << c.verified << " verified, " << slam.loops
            << " loops, " << c.refused_by_budget << " refused, " << slam.merges << " pose graphs merged\n";
  EXPECT_GE(slam.loops, 1);
  EXPECT_GE(slam.merges, 1);
  EXPECT_LE(slam.keyframe_ate_m, 0.6 * vio.keyframe_ate_m);
  EXPECT_LT(slam.lost, slam.frames / 50);
}

}  // namespace
}  // namespace canopy::estimator::slam
