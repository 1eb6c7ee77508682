// depth.sgbm in a graph: depth from the simulator's stereo frames with their stamps,
// mapped by the submapper; bad parameters are clear errors before anything runs.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace canopy {
namespace {

using ::testing::ContainsRegex;
using ::testing::HasSubstr;

// The fixture's forest mapped from `depth` (an instance's YAML, as under `components:`)
// instead of the simulator's true depth, seen by the forest rig's camera (320×240).
std::string graph(const std::string& depth) {
  return std::string(test::kLockstepSettings) +
         "include: [{file: " + test::graph_fixture("forest_mapping.yaml") +
         ", except: [depth]}]\ncomponents:\n  depth: " + depth +
         "\n  sink: {type: test.depth_sink, inputs: {in: /depth}}\n";
}

std::string sgbm(const std::string& params) {
  return "{type: depth.sgbm, params: {" + params +
         "}, inputs: {stereo: /cam/stereo}, outputs: {depth: /depth}}";
}

const std::vector<std::string> kOneSecondWithTheForestRig = {"--set", "sim.duration_s=1", "--set",
                                                             "sim.rig=" CANOPY_FOREST_RIG};

test::ProcessResult canopy(const std::string& command, const std::string& graph_file) {
  std::vector<std::string> args = {command, graph_file};
  args.insert(args.end(), kOneSecondWithTheForestRig.begin(), kOneSecondWithTheForestRig.end());
  return test::run_canopy(args);
}

TEST(SgbmDepth, MapsTheSimulatorsStereoFrames) {
  test::TempDir dir;
  const auto r = canopy("run", dir.write("sgbm.yaml", graph(sgbm("num_disparities: 64"))));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("depth 15: 320x240 32FC1, f 190 px, range 6.5 m"));
  // Every depth frame found the estimator state of its stamp.
  EXPECT_THAT(r.err,
              ContainsRegex("submapper: [1-9][0-9]* submaps, [0-9]+ bytes; 15 frames integrated, 0 dropped"));
}

TEST(SgbmDepth, BadParametersAreClearErrors) {
  test::TempDir dir;
  const auto r = canopy("check", dir.write("bad.yaml", graph(sgbm("num_disparities: 60"))));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.err, HasSubstr("num_disparities must be a positive multiple of 16, got 60"));
  const auto mode = canopy("check", dir.write("mode.yaml", graph(sgbm("mode: fast"))));
  EXPECT_NE(mode.exit_code, 0);
  EXPECT_THAT(mode.err, HasSubstr("3way"));
}

// depth.onnx checks its model when configured: `canopy check` already says what is wrong.
TEST(OnnxDepth, AMissingModelIsAnErrorBeforeAnythingRuns) {
  test::TempDir dir;
  const auto r = canopy("check", dir.write("onnx.yaml", graph("{type: depth.onnx, params: {model_path: " +
                                                              (dir.path() / "none.onnx").string() +
                                                              "}, inputs: {stereo: /cam/stereo}, "
                                                              "outputs: {depth: /depth}}")));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.err, HasSubstr("none.onnx' does not exist"));
}

}  // namespace
}  // namespace canopy
