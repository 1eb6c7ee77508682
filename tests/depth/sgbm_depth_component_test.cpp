// depth.sgbm in a graph: depth from the simulator's stereo frames with their stamps,
// mapped by the submapper; bad parameters are clear errors before anything runs.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace canopy {
namespace {

using ::testing::ContainsRegex;
using ::testing::HasSubstr;

std::string graph(const std::string& depth_params) {
  return R"(clock: sim
executor: lockstep
realtime_factor: 0
components:
  sim:
    type: sim.forest
    owns_clock: true
    params: {duration_s: 1, rig: )" CANOPY_FOREST_RIG R"(}
    inputs: {command: /control/command}
    outputs: {stereo: /cam/stereo, truth: /sim/truth, tf_static: /tf_static}
  depth: {type: depth.sgbm, params: {)" +
         depth_params + R"(}, inputs: {stereo: /cam/stereo}, outputs: {depth: /depth}}
  estimator:
    type: estimator.truth
    inputs: {truth: /sim/truth, frames: /cam/stereo, tf_static: /tf_static}
    outputs: {update: /estimator/update}
  submapper:
    type: submapper.octomap
    inputs: {depth: /depth, update: /estimator/update, tf_static: /tf_static}
    outputs: {submaps: /map/submaps}
  sink: {type: test.depth_sink, inputs: {in: /depth}}
)";
}

TEST(SgbmDepth, MapsTheSimulatorsStereoFrames) {
  test::TempDir dir;
  const auto r = test::run_canopy({"run", dir.write("sgbm.yaml", graph("num_disparities: 64"))});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("depth 15: 320x240 32FC1, f 190 px, range 6.5 m"));
  // Every depth frame found the estimator state of its stamp.
  EXPECT_THAT(r.err,
              ContainsRegex("submapper: [1-9][0-9]* submaps, [0-9]+ bytes; 15 frames integrated, 0 dropped"));
}

TEST(SgbmDepth, BadParametersAreClearErrors) {
  test::TempDir dir;
  const auto r = test::run_canopy({"check", dir.write("bad.yaml", graph("num_disparities: 60"))});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.err, HasSubstr("num_disparities must be a positive multiple of 16, got 60"));
  const auto mode = test::run_canopy({"check", dir.write("mode.yaml", graph("mode: fast"))});
  EXPECT_NE(mode.exit_code, 0);
  EXPECT_THAT(mode.err, HasSubstr("3way"));
}

// depth.onnx checks its model when configured: `canopy check` already says what is wrong.
TEST(OnnxDepth, AMissingModelIsAnErrorBeforeAnythingRuns) {
  test::TempDir dir;
  std::string yaml = graph("");
  yaml.replace(yaml.find("type: depth.sgbm, params: {}"), 28,
               "type: depth.onnx, params: {model_path: " + (dir.path() / "none.onnx").string() + "}");
  const auto r = test::run_canopy({"check", dir.write("onnx.yaml", yaml)});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.err, HasSubstr("none.onnx' does not exist"));
}

}  // namespace
}  // namespace canopy
