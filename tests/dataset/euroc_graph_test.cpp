// launch/euroc_vio.yaml as a user runs it: the EuRoC slice through dataset.euroc and
// estimator.vislam, evaluated with canopy-eval; and a wrong dataset path named clearly.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace canopy {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const fs::path kSlice = test::euroc_slice();

// launch/euroc_vio.yaml over the slice, results into `results`, with `extra` arguments.
test::ProcessResult run_slice(const fs::path& results, std::vector<std::string> extra = {}) {
  const std::string mav0 = (kSlice / "mav0").string();
  std::vector<std::string> args{
      "run",   CANOPY_SOURCE_DIR "/launch/euroc_vio.yaml",
      "--set", "dataset.path=" + mav0,
      "--set", "dataset.ground_truth=" + (kSlice / "gt_V1_01_easy_vicon2gt_openvins.csv").string(),
      "--set", "estimator.calibration.euroc=" + mav0,
      "--set", "recorder.directory=" + results.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  return test::run_canopy(args);
}

TEST(EurocGraph, EstimatesTheSliceToAFewMillimetres) {
  if (!fs::exists(kSlice / "mav0"))
    GTEST_SKIP() << "reference data not found: " << kSlice << " (../shared/data)";
  test::TempDir dir;
  const auto run = run_slice(dir.path());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.err, HasSubstr("dataset played to the end"));
  EXPECT_THAT(run.err, HasSubstr("94 frames"));  // the first one initialises
  const auto eval = test::run_program(fs::path(CANOPY_BINARY).parent_path().string() + "/canopy-eval",
                                      {"ate", "--ref", (dir.path() / "truth.tum").string(), "--est",
                                       (dir.path() / "estimate.tum").string(), "--format", "tum", "--json"},
                                      {});
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  const double rmse = std::stod(eval.out.substr(eval.out.find("\"rmse\":") + 7));
  RecordProperty("ate_rmse_m", std::to_string(rmse));
  EXPECT_LT(rmse, 0.01);
}

// On the wall clock the slice takes its own 5.7 s, and the estimate is the same.
TEST(EurocGraph, PlaysInRealTimeOnTheWallClock) {
  if (!fs::exists(kSlice / "mav0"))
    GTEST_SKIP() << "reference data not found: " << kSlice << " (../shared/data)";
  test::TempDir dir;
  const std::string mav0 = (kSlice / "mav0").string();
  const std::string graph =
      dir.write("realtime.yaml",
                "graph: euroc_realtime\nclock: system\nexecutor: threaded\ncomponents:\n"
                "  dataset:\n    type: dataset.euroc\n    params: {path: " +
                    mav0 +
                    "}\n"
                    "    outputs: {stereo: /cam/stereo, imu: /imu, tf_static: /tf_static}\n"
                    "  estimator:\n    type: estimator.vislam\n    params: {calibration.euroc: " +
                    mav0 +
                    "}\n"
                    "    inputs: {stereo: /cam/stereo, imu: /imu, tf_static: /tf_static}\n"
                    "    outputs: {odometry: /estimator/odometry}\n");
  const auto start = std::chrono::steady_clock::now();
  const auto run = test::run_canopy({"run", graph});
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.err, HasSubstr("dataset played to the end"));
  EXPECT_THAT(run.err, HasSubstr("94 frames, "));
  EXPECT_THAT(run.err, HasSubstr(" 0 lost"));
  EXPECT_GT(wall_s, 5.5);  // paced: the slice spans 5.7 s
}

TEST(EurocGraph, NamesAMissingDataset) {
  const auto run = test::run_canopy(
      {"check", CANOPY_SOURCE_DIR "/launch/euroc_vio.yaml", "--set", "dataset.path=/nonexistent/mav0"});
  EXPECT_NE(run.exit_code, 0);
  EXPECT_THAT(run.err, HasSubstr("/nonexistent/mav0: not a folder"));
}

// mode slam over the slice: 5.7 s is too short for a place to be old enough to revisit
// (20 s), so its keyframes are queried, none closes a loop, and the estimate is VIO's.
TEST(EurocGraph, SlamModeQueriesEveryKeyframeAndClosesNoLoopOnAShortSlice) {
  if (!fs::exists(kSlice / "mav0"))
    GTEST_SKIP() << "reference data not found: " << kSlice << " (../shared/data)";
  test::TempDir dir;
  const auto run = run_slice(dir.path(), {"--set", "estimator.mode=slam"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.err, HasSubstr("dataset played to the end"));
  EXPECT_THAT(run.err, ::testing::ContainsRegex("loop closing: [1-9][0-9]* keyframes queried"));
  EXPECT_THAT(run.err, HasSubstr(" 0 loops closed"));
}

TEST(EurocGraph, NamesAMissingVocabulary) {
  if (!fs::exists(kSlice / "mav0")) {  // the estimator reads the slice's calibration before the vocabulary
    GTEST_SKIP() << "reference data not found: " << kSlice << " (../shared/data)";
  }
  const auto run =
      test::run_canopy({"check", CANOPY_SOURCE_DIR "/launch/euroc_vio.yaml", "--set", "estimator.mode=slam",
                        "--set", "estimator.loop.vocabulary=/nonexistent/forest.voc"});
  EXPECT_NE(run.exit_code, 0);
  EXPECT_THAT(run.err, HasSubstr("vocabulary /nonexistent/forest.voc: cannot open it"));
  EXPECT_THAT(run.err, HasSubstr("1 error"));
}

}  // namespace
}  // namespace canopy
