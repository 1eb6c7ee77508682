// A simulated forest flight recorded by recorder.euroc replays through dataset.euroc into
// estimator.vislam (launch/euroc_vio.yaml): the recording holds every frame, IMU sample
// and truth state, and the estimate from it follows the truth.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "test_support.hpp"

namespace canopy {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr double kTimeout_s = 600;

// The forest stack (estimator.drift in the loop) flying one goal 12 m ahead, with the
// simulator's IMU bound and recorder.euroc beside it.
std::string recording_graph(const fs::path& out) {
  return "graph: record_euroc\nclock: sim\nexecutor: lockstep\nrealtime_factor: 0\nstop_timeout_s: 60\n"
         "include: " CANOPY_SOURCE_DIR
         "/launch/forest_autonomy.yaml\n"
         "components:\n"
         "  sim:\n"
         "    type: sim.forest\n"
         "    owns_clock: true\n"
         "    params: {duration_s: 60, forest.seed: 1, seed: 1, rig: " CANOPY_FOREST_RIG
         "}\n"
         "    inputs: {command: /control/command}\n"
         "    outputs: {stereo: /cam/stereo, imu: /imu, truth: /sim/truth, status: /sim/status, tf_static: "
         "/tf_static}\n"
         "  mission:\n"
         "    type: mission.lawnmower\n"
         "    params: {length_m: 12, width_m: 0, altitude_m: 1.5, goal_timeout_s: 50}\n"
         "    inputs: {odometry: /estimator/odometry, sim_status: /sim/status}\n"
         "    outputs: {goal: /mission/goal, status: /mission/status}\n"
         "  euroc:\n"
         "    type: recorder.euroc\n"
         "    params: {directory: " +
         (out / "recording").string() +
         "}\n"
         "    inputs: {stereo: /cam/stereo, imu: /imu, truth: /sim/truth, tf_static: /tf_static}\n";
}

TEST(EurocRecording, AFlightReplaysIntoTheEstimator) {
  test::TempDir dir;
  const std::string graph = dir.write("record.yaml", recording_graph(dir.path()));
  const auto flight =
      test::run_canopy({"run", graph, "--set", "recorder.directory=" + (dir.path() / "flight").string(),
                        "--set", "submapper.export_mesh=''"},
                       -1, kTimeout_s);
  ASSERT_EQ(flight.exit_code, 0) << flight.err;
  EXPECT_THAT(flight.err, HasSubstr("mission completed: 1 of 1 goals reached"));
  EXPECT_THAT(flight.err, HasSubstr("euroc: wrote "));
  const fs::path mav0 = dir.path() / "recording" / "mav0";
  for (const char* file : {"cam0/sensor.yaml", "cam1/sensor.yaml", "imu0/sensor.yaml", "cam0/data.csv",
                           "imu0/data.csv", "state_groundtruth_estimate0/data.csv"}) {
    EXPECT_TRUE(fs::exists(mav0 / file)) << file;
  }

  const auto replay = test::run_canopy(
      {"run", CANOPY_SOURCE_DIR "/launch/euroc_vio.yaml", "--set", "dataset.path=" + mav0.string(), "--set",
       "dataset.ground_truth=''", "--set", "estimator.calibration.euroc=" + mav0.string(), "--set",
       "recorder.directory=" + (dir.path() / "replay").string(),
       // Iterations only: a wall-clock budget under a loaded CI makes the ATE vary run to run.
       "--set", "estimator.optimisation.max_time_s=0"},
      -1, kTimeout_s);
  ASSERT_EQ(replay.exit_code, 0) << replay.err;
  EXPECT_THAT(replay.err, HasSubstr("dataset played to the end"));
  EXPECT_THAT(replay.err, HasSubstr(" 0 lost"));
  const auto eval =
      test::run_program(fs::path(CANOPY_BINARY).parent_path().string() + "/canopy-eval",
                        {"ate", "--ref", (dir.path() / "replay" / "truth.tum").string(), "--est",
                         (dir.path() / "replay" / "estimate.tum").string(), "--format", "tum", "--json"},
                        {});
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  const double rmse = std::stod(eval.out.substr(eval.out.find("\"rmse\":") + 7));
  RecordProperty("ate_rmse_m", std::to_string(rmse));
  EXPECT_LT(rmse, 0.15);  // over about 14 m flown
}

}  // namespace
}  // namespace canopy
