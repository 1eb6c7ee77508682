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

// The fixture's flight (forest_flight.yaml: true depth and state, planner.ompl, mpc.linear)
// in forest 3 for up to 90 s, towards the goals of `mission` (an instance's YAML body, as
// under `mission:`). `except` leaves out fixture instances that `extra` defines its own way.
std::string mission_graph(const std::string& mission, const std::vector<std::string>& except = {},
                          const std::string& extra = "") {
  std::string excepted;
  for (const auto& name : except) excepted += (excepted.empty() ? "" : ", ") + name;
  return std::string(test::kLockstepSettings) +
         "include: [{file: " + test::graph_fixture("forest_flight.yaml") + ", except: [" + excepted +
         "]}]\ncomponents:\n  mission:\n    " + mission + R"(
    inputs: {odometry: /estimator/odometry, sim_status: /sim/status}
    outputs: {goal: /mission/goal, status: /mission/status}
)" + extra;
}

// `canopy COMMAND graph_file` with the flight's settings and `sets` (INSTANCE.PARAM=VALUE).
test::ProcessResult canopy(const std::string& command, const std::string& graph_file,
                           const std::vector<std::string>& sets) {
  std::vector<std::string> args = {command, graph_file};
  for (const std::string& set :
       std::vector<std::string>{"sim.duration_s=90", "sim.forest.seed=3", "depth.frame_stride=3"})
    args.insert(args.end(), {"--set", set});
  for (const std::string& set : sets) args.insert(args.end(), {"--set", set});
  return test::run_canopy(args, -1, kFlightTimeout_s);
}

TEST(ClosedLoop, FliesASeededMissionThroughTheForest) {
  test::TempDir dir;
  const auto r =
      canopy("run",
             dir.write("mission.yaml", mission_graph("type: mission.waypoints\n"
                                                     "    params: {waypoints: [15, 4, 1.5, 25, -6, 1.5]}")),
             {"planner.iterations=1500"});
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
  // The planner checks and continues the trajectory as anchoring moved it; the controller
  // flies the anchored reference.
  const std::string graph =
      mission_graph("type: mission.out_and_back\n    params: {distance_m: 10, legs: 3, spacing_m: 5}",
                    {"estimator", "planner", "controller"}, R"(  estimator:
    type: estimator.drift
    params: {drift_fraction: 0.03}
    inputs: {truth: /sim/truth, frames: /cam/stereo, tf_static: /tf_static}
    outputs: {odometry: /estimator/odometry, update: /estimator/update}
  planner:
    type: planner.ompl
    params: {iterations: 1500}
    inputs: {goal: /mission/goal, odometry: /estimator/odometry, update: /estimator/update,
             submaps: /map/submaps, submap_poses: /map/submap_poses, anchored: /anchor/trajectory}
    outputs: {trajectory: /planner/trajectory, status: /planner/status}
  anchor:
    type: anchor.elastic
    inputs: {trajectory: /planner/trajectory, update: /estimator/update, odometry: /estimator/odometry}
    outputs: {reference: /control/reference, anchored: /anchor/trajectory}
  controller:
    type: mpc.linear
    inputs: {reference: /control/reference}
    outputs: {command: /control/command}
)");
  const auto r = canopy("run", dir.write("loop.yaml", graph), {});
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
    const std::string graph = mission_graph(
        "type: mission.waypoints\n    params: {waypoints: [15, 4, 1.5]}", {},
        "  log: {type: test.truth_log, params: {path: " + log + "}, inputs: {in: /sim/truth}}\n");
    const auto r =
        canopy("run", dir.write("flight.yaml", graph), {"planner.iterations=800", "sim.duration_s=8"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    flight = dir.read("truth.txt");
  }
  EXPECT_GT(flights[0].size(), 1000u);
  EXPECT_EQ(flights[0], flights[1]);
}

TEST(ClosedLoop, AMissionThatCannotFinishFailsTheRun) {
  test::TempDir dir;
  // The goal lies inside a trunk-free but never observable place: underground.
  const auto r =
      canopy("run",
             dir.write("mission.yaml", mission_graph("type: mission.waypoints\n    params: {waypoints: "
                                                     "[5, 0, -3], goal_timeout_s: 5, on_timeout: fail}")),
             {"planner.iterations=500"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.err, HasSubstr("mission failed: goal 0 timed out"));
}

TEST(ClosedLoop, BadParametersAreClearErrors) {
  test::TempDir dir;
  const auto planner = canopy("check", dir.write("a.yaml", mission_graph("type: mission.waypoints")),
                              {"planner.planner=RRTfast"});
  EXPECT_NE(planner.exit_code, 0);
  EXPECT_THAT(planner.err, HasSubstr("RRTfast"));
  EXPECT_THAT(planner.err, HasSubstr("InformedRRTstar"));
  const auto waypoints = canopy(
      "check", dir.write("b.yaml", mission_graph("type: mission.waypoints\n    params: {waypoints: [1, 2]}")),
      {});
  EXPECT_NE(waypoints.exit_code, 0);
  EXPECT_THAT(waypoints.err, ::testing::ContainsRegex("b.yaml:[0-9]+:[0-9]+: error: parameter 'waypoints' of "
                                                      "instance 'mission' \\(type mission.waypoints\\) must "
                                                      "have a positive multiple of 3 elements, got 2"));
}

}  // namespace
}  // namespace canopy
