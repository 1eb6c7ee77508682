// mpc.linear and control.geometric close the loop in sim.forest (an empty world)
// with estimator.truth, and hover safely without a state estimate.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <sstream>

#include "test_support.hpp"

namespace canopy {
namespace {

using ::testing::HasSubstr;

std::string flight(const test::TempDir& dir, const std::string& controller, bool with_odometry) {
  std::ostringstream yaml;
  yaml << "clock: sim\nexecutor: lockstep\nrealtime_factor: 0\ncomponents:\n"
       << "  sim: {type: sim.forest, owns_clock: true, params: {duration_s: 7, forest.trees_per_hectare: 0,"
       << " rig: " CANOPY_SMALL_RIG "},"
       << " inputs: {command: /control/command}, outputs: {truth: /sim/truth}}\n"
       << "  estimator: {type: estimator.truth, inputs: {truth: /sim/truth}, outputs: {odometry: "
          "/estimator/odometry}}\n"
       << "  plan: {type: test.line_trajectory, params: {from: [0, 0, 1.5], to: [6, -2, 2.5], duration_s: 4},"
       << " outputs: {out: /planner/trajectory}}\n"
       << "  controller: {type: " << controller << ", inputs: {"
       << (with_odometry ? "odometry: /estimator/odometry, " : "") << "trajectory: /planner/trajectory},"
       << " outputs: {command: /control/command}}\n"
       << "  log: {type: test.truth_log, params: {path: " << (dir.path() / "truth.txt").string()
       << "}, inputs: {in: /sim/truth}}\n";
  return yaml.str();
}

Eigen::Vector3d last_position(const std::string& log) {
  std::istringstream line(log.substr(log.rfind('\n', log.size() - 2) + 1));
  std::string stamp;
  Eigen::Vector3d p;
  line >> stamp >> p.x() >> p.y() >> p.z();
  return p;
}

class ClosedLoop : public ::testing::TestWithParam<std::string> {};

TEST_P(ClosedLoop, FliesTheTrajectory) {
  test::TempDir dir;
  const auto r = test::run_canopy({"run", dir.write("flight.yaml", flight(dir, GetParam(), true))});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("odometry received: tracking"));
  const Eigen::Vector3d end = last_position(dir.read("truth.txt"));
  EXPECT_LT((end - Eigen::Vector3d(6, -2, 2.5)).norm(), 0.1) << end.transpose();
}

INSTANTIATE_TEST_SUITE_P(Controllers, ClosedLoop, ::testing::Values("mpc.linear", "control.geometric"),
                         [](const auto& info) { return info.param == "mpc.linear" ? "mpc" : "geometric"; });

// Without odometry the controller hovers and says so: the drone stays where it started.
TEST(Controller, HoversWithoutOdometry) {
  test::TempDir dir;
  const auto r = test::run_canopy({"run", dir.write("blind.yaml", flight(dir, "mpc.linear", false))});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("no odometry yet: hovering"));
  EXPECT_LT((last_position(dir.read("truth.txt")) - Eigen::Vector3d(0, 0, 1.5)).norm(), 0.05);
}

}  // namespace
}  // namespace canopy
