// planner.ompl and mission.* in the closed loop: the simulated forest, ground-truth
// estimator and depth, submaps, planning and the linear MPC fly a seeded mission in
// lockstep — no collision, every goal reached — and bad parameters are clear errors.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace canopy {
namespace {

using ::testing::ContainsRegex;
using ::testing::HasSubstr;
using ::testing::Not;

// A flight takes 10–30 s of wall time on a free core; CI runs two tests at once.
constexpr double kFlightTimeout_s = 240;

std::string mission_graph(const std::string& mission, const std::string& planner_params) {
  return R"(clock: sim
executor: lockstep
realtime_factor: 0
components:
  sim:
    type: sim.forest
    owns_clock: true
    params: {duration_s: 90, forest.seed: 3, rig: )" CANOPY_SMALL_RIG R"(}
    inputs: {command: /control/command}
    outputs: {stereo: /cam/stereo, truth: /sim/truth, depth: /sim/depth, status: /sim/status, tf_static: /tf_static}
  depth:
    type: depth.truth
    params: {max_depth_m: 6.5, frame_stride: 3}
    inputs: {truth: /sim/depth}
    outputs: {depth: /depth}
  estimator:
    type: estimator.truth
    inputs: {truth: /sim/truth, frames: /cam/stereo, tf_static: /tf_static}
    outputs: {odometry: /estimator/odometry, update: /estimator/update}
  submapper:
    type: submapper.octomap
    inputs: {depth: /depth, update: /estimator/update, tf_static: /tf_static}
    outputs: {submaps: /map/submaps, poses: /map/submap_poses}
  planner:
    type: planner.ompl
    params: {)" +
         planner_params +
         R"(}
    inputs: {goal: /mission/goal, odometry: /estimator/odometry, update: /estimator/update,
             submaps: /map/submaps, submap_poses: /map/submap_poses}
    outputs: {trajectory: /planner/trajectory, status: /planner/status}
  controller:
    type: mpc.linear
    inputs: {odometry: /estimator/odometry, trajectory: /planner/trajectory}
    outputs: {command: /control/command}
  mission:
    )" + mission +
         R"(
    inputs: {odometry: /estimator/odometry, sim_status: /sim/status}
    outputs: {goal: /mission/goal, status: /mission/status}
)";
}

TEST(ClosedLoop, FliesASeededMissionThroughTheForest) {
  test::TempDir dir;
  const auto r = test::run_canopy(
      {"run",
       dir.write("mission.yaml",
                 mission_graph("type: mission.waypoints\n    params: {waypoints: [15, 4, 1.5, 25, -6, 1.5]}",
                               "iterations: 1500"))},
      -1, kFlightTimeout_s);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("mission completed: 2 of 2 goals reached"));
  EXPECT_THAT(r.err, Not(HasSubstr("contact with")));
  EXPECT_THAT(r.err, ContainsRegex("/planner/trajectory +[1-9][0-9]*"));
}

// Out, back and out again with a drifting estimator: turning out again at the start
// closes a loop, the estimator re-estimates the keyframes, submaps and the anchored
// reference move with them.
TEST(ClosedLoop, FliesThroughALoopClosureWithAnchoring) {
  test::TempDir dir;
  std::string graph = mission_graph(
      "type: mission.out_and_back\n    params: {distance_m: 10, legs: 3, spacing_m: 5}", "iterations: 1500");
  const std::string truth = "type: estimator.truth";
  graph.replace(graph.find(truth), truth.size(), "type: estimator.drift\n    params: {drift_fraction: 0.03}");
  graph.replace(graph.find("inputs: {odometry: /estimator/odometry, trajectory: /planner/trajectory}"), 72,
                "inputs: {reference: /control/reference}");
  // The planner checks and continues the trajectory as anchoring moved it.
  const std::string poses = "submap_poses: /map/submap_poses}";
  graph.replace(graph.find(poses), poses.size(),
                "submap_poses: /map/submap_poses, anchored: /anchor/trajectory}");
  graph +=
      "  anchor:\n    type: anchor.elastic\n"
      "    inputs: {trajectory: /planner/trajectory, update: /estimator/update, odometry: "
      "/estimator/odometry}\n"
      "    outputs: {reference: /control/reference, anchored: /anchor/trajectory}\n";
  const auto r = test::run_canopy({"run", dir.write("loop.yaml", graph)}, -1, kFlightTimeout_s);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("mission completed: 6 of 6 goals reached"));
  EXPECT_THAT(r.err, Not(HasSubstr("contact with")));
  EXPECT_THAT(r.err, ContainsRegex("estimator: .*[1-9][0-9]* loop closures"));
  EXPECT_THAT(r.err, ContainsRegex("anchor: [1-9][0-9]* trajectories, [1-9][0-9]* deformations"));
}

// Lockstep, seeded simulation and iteration-limited planning: the same flight twice.
TEST(ClosedLoop, SeededFlightsRepeatExactly) {
  test::TempDir dir;
  std::string flights[2];
  for (std::string& flight : flights) {
    const std::string log = (dir.path() / "truth.txt").string();
    std::string graph =
        mission_graph("type: mission.waypoints\n    params: {waypoints: [15, 4, 1.5]}", "iterations: 800");
    graph.replace(graph.find("duration_s: 90"), 14, "duration_s: 8");
    graph += "  log: {type: test.truth_log, params: {path: " + log + "}, inputs: {in: /sim/truth}}\n";
    const auto r = test::run_canopy({"run", dir.write("flight.yaml", graph)}, -1, kFlightTimeout_s);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    flight = dir.read("truth.txt");
  }
  EXPECT_GT(flights[0].size(), 1000u);
  EXPECT_EQ(flights[0], flights[1]);
}

TEST(ClosedLoop, AMissionThatCannotFinishFailsTheRun) {
  test::TempDir dir;
  // The goal lies inside a trunk-free but never observable place: underground.
  const auto r = test::run_canopy(
      {"run",
       dir.write("mission.yaml", mission_graph("type: mission.waypoints\n    params: {waypoints: [5, 0, -3], "
                                               "goal_timeout_s: 5, on_timeout: fail}",
                                               "iterations: 500"))},
      -1, kFlightTimeout_s);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.err, HasSubstr("mission failed: goal 0 timed out"));
}

TEST(ClosedLoop, BadParametersAreClearErrors) {
  test::TempDir dir;
  const auto planner = test::run_canopy(
      {"check", dir.write("a.yaml", mission_graph("type: mission.waypoints", "planner: RRTfast"))});
  EXPECT_NE(planner.exit_code, 0);
  EXPECT_THAT(planner.err, HasSubstr("RRTfast"));
  EXPECT_THAT(planner.err, HasSubstr("InformedRRTstar"));
  const auto waypoints = test::run_canopy(
      {"check",
       dir.write("b.yaml", mission_graph("type: mission.waypoints\n    params: {waypoints: [1, 2]}", ""))});
  EXPECT_NE(waypoints.exit_code, 0);
  EXPECT_THAT(waypoints.err, ::testing::ContainsRegex("b.yaml:[0-9]+:[0-9]+: error: parameter 'waypoints' of "
                                                      "instance 'mission' \\(type mission.waypoints\\) must "
                                                      "have a positive multiple of 3 elements, got 2"));
}

}  // namespace
}  // namespace canopy
