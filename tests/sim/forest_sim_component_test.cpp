// sim.forest in a graph: it flies the commands it gets, renders what is subscribed,
// reports collisions, and a seeded lockstep run is bit-for-bit repeatable.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "test_support.hpp"

namespace canopy {
namespace {

using ::testing::HasSubstr;

// The fixture's simulator flown by a pattern of attitudes, its truth and frames logged.
std::string flight_graph(const test::TempDir& dir) {
  std::ostringstream yaml;
  yaml << test::kLockstepSettings << "include: " << test::graph_fixture("forest_sim.yaml")
       << "\ncomponents:\n"
       << "  pilot: {type: test.attitude_pattern, outputs: {out: /control/command}}\n"
       << "  truth: {type: test.truth_log, params: {path: " << (dir.path() / "truth.txt").string()
       << "}, inputs: {in: /sim/truth}}\n"
       << "  frames: {type: test.frame_digest, params: {path: " << (dir.path() / "frames.txt").string()
       << "}, inputs: {in: /cam/stereo}}\n";
  return yaml.str();
}

struct Flight {
  std::string truth, frames;
  test::ProcessResult result;
};

Flight fly(double duration_s) {
  test::TempDir dir;
  const auto graph = dir.write("flight.yaml", flight_graph(dir));
  Flight f;
  f.result = test::run_canopy({"run", graph, "--set", "sim.duration_s=" + std::to_string(duration_s), "--set",
                               "sim.forest.size_m=40", "--set", "sim.camera.pixel_noise=2", "--set",
                               "sim.export_dir=" + (dir.path() / "world").string()});
  f.truth = dir.read("truth.txt");
  f.frames = dir.read("frames.txt");
  EXPECT_THAT(dir.read("world/trees.csv"), HasSubstr("x,y,radius,height\n"));
  return f;
}

// A 3-vector parameter of the wrong length, or with text in it, is an error at its
// file:line:column, before anything runs.
TEST(ForestSim, ABadThreeVectorParameterIsNamedWithItsLine) {
  test::TempDir dir;
  auto check = [&](const std::string& wind) {
    return test::run_canopy(
        {"check", dir.write("wind.yaml",
                            "clock: sim\ncomponents:\n  sim:\n    type: sim.forest\n    owns_clock: true\n"
                            "    params: {rig: " CANOPY_SMALL_RIG ", vehicle.wind_mps: " +
                                wind + "}\n")});
  };
  const auto short_list = check("[1, 2]");
  EXPECT_NE(short_list.exit_code, 0);
  EXPECT_THAT(short_list.err, ::testing::ContainsRegex(
                                  "wind.yaml:6:[0-9]+: error: parameter 'vehicle.wind_mps' of instance 'sim' "
                                  "\\(type sim.forest\\) must have 3 elements, got 2"));
  EXPECT_THAT(short_list.err,
              HasSubstr("expected double[] in [-100, 100], of 3 elements: wind velocity in W"));
  EXPECT_THAT(
      check("[1, east, 0]").err,
      ::testing::ContainsRegex("wind.yaml:6:[0-9]+: error: parameter 'vehicle.wind_mps' .*: element 1 "
                               "is not a number: 'east'"));
  EXPECT_EQ(check("[1, 2, 0]").exit_code, 0);
}

// `canopy components sim.forest` documents every parameter and port although the
// defaults name no rig file, and says why configure stopped.
TEST(ForestSim, IsDescribedWithoutARigFile) {
  const auto r = test::run_canopy({"components", "sim.forest"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("vehicle.wind_mps: double[] = [0, 0, 0]  (in [-100, 100], of 3 elements)"));
  EXPECT_THAT(r.out, HasSubstr("tf_static: tf2_msgs/msg/TFMessage"));
  EXPECT_THAT(r.out, HasSubstr("(configure with default parameters stopped: parameter rig is required"));
}

// Two seeded lockstep flights give identical ground truth and identical images.
TEST(ForestSim, LockstepFlightIsRepeatable) {
  const Flight a = fly(2.0), b = fly(2.0);
  ASSERT_EQ(a.result.exit_code, 0) << a.result.err;
  // 100 Hz, t in [0, 2]: the last one, sent with the simulator's stop, is delivered too.
  EXPECT_EQ(std::count(a.truth.begin(), a.truth.end(), '\n'), 201);
  EXPECT_EQ(std::count(a.frames.begin(), a.frames.end(), '\n'), 30);  // 15 Hz
  EXPECT_EQ(a.truth, b.truth);
  EXPECT_EQ(a.frames, b.frames);
  // The pitch command moved it forward (+x) while the thrust held its height.
  std::istringstream last_line(a.truth.substr(a.truth.rfind('\n', a.truth.size() - 2) + 1));
  std::string stamp;
  double x, y, z;
  last_line >> stamp >> x >> y >> z;
  EXPECT_GT(x, 0.3);
  EXPECT_NEAR(z, 1.5, 0.3);
}

// Without a camera subscriber no frame is rendered; 60 s of sim time are quick.
TEST(ForestSim, NoConsumersNoRendering) {
  test::TempDir dir;
  const auto graph = dir.write("idle.yaml", R"(clock: sim
executor: lockstep
realtime_factor: 0
components:
  sim: {type: sim.forest, owns_clock: true, params: {duration_s: 60, rig: )" CANOPY_SMALL_RIG R"(},
        outputs: {stereo: /cam/stereo, imu: /imu}}
)");
  const auto r = test::run_canopy({"run", graph});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_LT(r.seconds, 10.0);
  EXPECT_THAT(r.err, ::testing::ContainsRegex("/imu +12001 "));  // t = 0 … 60 s at 200 Hz
  EXPECT_THAT(r.err, ::testing::ContainsRegex("/cam/stereo +0 "));
}

// Flying into a trunk is detected, reported, and can end the run.
TEST(ForestSim, CollisionEndsTheRun) {
  test::TempDir dir;
  const auto graph =
      dir.write("crash.yaml",
                std::string(test::kLockstepSettings) + "include: " + test::graph_fixture("forest_sim.yaml") +
                    "\ncomponents:\n"
                    "  pilot: {type: test.attitude_pattern, params: {pitch_deg: 15}, outputs: {out: "
                    "/control/command}}\n");
  const auto r =
      test::run_canopy({"run", graph, "--set", "sim.duration_s=60", "--set", "sim.stop_on_collision=true",
                        "--set", "sim.forest.trees_per_hectare=1500", "--set", "sim.forest.min_spacing_m=1.0",
                        "--set", "sim.forest.clear_radius_m=0.5"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, ::testing::ContainsRegex("ended: sim: contact with (tree [0-9]+|ground)"));
}

// The reference pipeline: the simulator feeding depth.truth and estimator.drift.
TEST(ForestSim, FeedsReferenceDepthAndEstimator) {
  test::TempDir dir;
  const auto graph = dir.write("reference.yaml", std::string(test::kLockstepSettings) + "include: " +
                                                     test::graph_fixture("forest_sim.yaml") + R"(
components:
  pilot: {type: test.attitude_pattern, outputs: {out: /control/command}}
  depth: {type: depth.truth, params: {stddev_per_m2: 0.01, max_depth_m: 6.5}, inputs: {truth: /sim/depth}, outputs: {depth: /depth}}
  images: {type: test.depth_sink, inputs: {in: /depth}}
  estimator: {type: estimator.drift, inputs: {truth: /sim/truth}, outputs: {odometry: /estimator/odometry, update: /estimator/update}}
  truth: {type: test.truth_log, params: {path: )" + (dir.path() / "estimate.txt").string() +
                                                     R"(}, inputs: {in: /estimator/odometry}}
)");
  const auto r = test::run_canopy({"run", graph, "--set", "sim.duration_s=3"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, ::testing::ContainsRegex("/depth +45 "));  // 15 Hz for 3 s
  EXPECT_THAT(r.err, ::testing::ContainsRegex("/estimator/update +45 "));
  EXPECT_THAT(r.err, ::testing::ContainsRegex("/estimator/odometry +301 "));  // the truth rate, t in [0, 3]
  EXPECT_THAT(r.err, HasSubstr("images: depth 45: 160x120 32FC1, f 95 px, range 6.5 m"));
  const std::string estimate = dir.read("estimate.txt");
  EXPECT_EQ(std::count(estimate.begin(), estimate.end(), '\n'), 301);
}

TEST(ForestSim, ShippedReferenceGraphRuns) {
  const auto r = test::run_canopy({"run", std::string(CANOPY_SOURCE_DIR) + "/launch/sim_reference.yaml",
                                   "--set", "sim.duration_s=1", "--set", "sim.rig=" CANOPY_SMALL_RIG});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("dds out /estimator/odometry"));
}

}  // namespace
}  // namespace canopy
