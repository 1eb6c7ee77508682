#include "canopy/planner/replanner.hpp"

#include <gtest/gtest.h>

#include "planner_test_maps.hpp"

namespace canopy::planner {
namespace {

using Eigen::Vector3d;

constexpr std::int64_t kSecond = 1'000'000'000;

ReplannerOptions fast_options() {
  seed_planning(1);  // OMPL's sampling, seeded as the component does: the same plans every run
  ReplannerOptions o;
  o.path.planner = "RRTConnect";
  o.path.time_limit_s = 0.2;
  o.path.altitude_min_m = 0.5;
  o.path.altitude_max_m = 2.5;
  return o;
}

// Observed free space x in [0, 12), y in [-5, 5), z in [0, 3), with optional pillars.
FreeSpaceGrid::DenseVoxels free_box(const std::vector<Eigen::Vector2d>& pillars = {}) {
  return test::dense_box({0, -50, 0}, {120, 50, 30}, 0.1, [pillars](const Vector3d& c) {
    for (const auto& p : pillars)
      if ((c.head<2>() - p).norm() < 0.3) return true;
    return false;
  });
}

// The same free box with a closed wall, 0.3 m thick, across x = 6.
FreeSpaceGrid::DenseVoxels closed_wall_at_x6() {
  return test::dense_box({0, -50, 0}, {120, 50, 30}, 0.1,
                         [](const Vector3d& c) { return std::abs(c.x() - 6) < 0.15; });
}

double clearance_to(const PlannedTrajectory& t, const Eigen::Vector2d& pillar) {
  double nearest = 1e9;
  for (const auto& s : t.states) nearest = std::min(nearest, (s.position.head<2>() - pillar).norm());
  return nearest;
}

TEST(Replanner, PlansToAKnownGoalAndKeepsTheTrajectory) {
  Replanner planner(fast_options());
  planner.space().set_submap(0, 0, 1, Eigen::Isometry3d::Identity(), free_box());
  EXPECT_FALSE(planner.step(0, {1, 0, 1.5}, Vector3d::Zero(), 0).has_value());  // no goal yet
  planner.set_goal({10, 2, 1.5});
  const auto report = planner.step(0, {1, 0, 1.5}, Vector3d::Zero(), 0);
  ASSERT_TRUE(report.has_value());
  EXPECT_EQ(report->reason, ReplanReason::new_goal);
  EXPECT_TRUE(report->accepted);
  ASSERT_TRUE(planner.trajectory().has_value());
  EXPECT_FALSE(planner.trajectory()->to_subgoal);
  EXPECT_LT((planner.trajectory()->states.back().position - Vector3d(10, 2, 1.5)).norm(), 1e-9);
  const auto id = planner.trajectory()->plan_id;
  // Nothing changed: the trajectory stays (stability).
  EXPECT_FALSE(planner.step(kSecond / 5, {1.1, 0, 1.5}, Vector3d::Zero(), 0).has_value());
  EXPECT_EQ(planner.trajectory()->plan_id, id);
  // A periodic plan after replan_period_s, not faster: rejected, and the next one waits
  // its period again (not every step).
  const TrajectoryState at_2s = planner.trajectory()->at(2 * kSecond + kSecond / 10);
  const auto periodic = planner.step(2 * kSecond + kSecond / 10, at_2s.position, at_2s.velocity, at_2s.yaw);
  ASSERT_TRUE(periodic.has_value());
  EXPECT_EQ(periodic->reason, ReplanReason::periodic);
  EXPECT_FALSE(periodic->accepted);
  const TrajectoryState later = planner.trajectory()->at(2 * kSecond + 3 * kSecond / 10);
  EXPECT_FALSE(
      planner.step(2 * kSecond + 3 * kSecond / 10, later.position, later.velocity, later.yaw).has_value());
}

// The lawnmower's lane end: the goal's heading says where the vehicle goes on past it,
// and from look_ahead_m before the goal the camera turns that way (within the trajectory's
// look limit), so the way round the corner is seen before the goal is passed.
TEST(Replanner, NearAGoalTheHeadingTurnsTowardsTheWayOnPastIt) {
  const auto headings = [](const Vector3d& goal, const std::optional<Vector3d>& onward) {
    Replanner planner(fast_options());
    planner.space().set_submap(0, 0, 1, Eigen::Isometry3d::Identity(), free_box());
    planner.set_goal(goal, onward);
    EXPECT_TRUE(planner.step(0, {1, 0, 1.5}, Vector3d::Zero(), 0).has_value());
    std::vector<double> yaws;
    for (const auto& s : planner.trajectory()->states) yaws.push_back(s.yaw);
    return yaws;
  };
  const auto turned = [](const std::vector<double>& yaws) {
    return yaws[yaws.size() / 2];  // half way along the lane
  };
  const double limit = fast_options().trajectory.look_towards_max_rad;
  // 5 m before the goal, within look_ahead_m (8): the look point is 3 m past it, to the side.
  const auto left = headings({6, 0, 1.5}, Vector3d(0, 1, 0));
  EXPECT_GT(turned(left), 0.2);
  for (const double yaw : left) EXPECT_LE(yaw, limit + 1e-9);
  EXPECT_LT(turned(headings({6, 0, 1.5}, Vector3d(0, -1, 0))), -0.2);
  // Without a way on, or far from the goal, the heading stays towards the goal.
  for (const double yaw : headings({6, 0, 1.5}, std::nullopt)) EXPECT_NEAR(yaw, 0, 1e-6);
  for (const double yaw : headings({11, 0, 1.5}, Vector3d(0, 1, 0))) EXPECT_NEAR(yaw, 0, 1e-6);
}

// At take-off the goal comes before the first submap: that attempt finds nothing, and
// the next one comes with the first submap, not a retry period later.
TEST(Replanner, AnAttemptWithoutAMapIsRetriedAsSoonAsTheFirstSubmapArrives) {
  Replanner planner(fast_options());
  planner.set_goal({10, 0, 1.5});
  const auto first = planner.step(0, {1, 0, 1.5}, Vector3d::Zero(), 0);
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->submaps_in_subset, 0u);
  EXPECT_FALSE(planner.step(kSecond / 10, {1, 0, 1.5}, Vector3d::Zero(), 0).has_value());  // nothing new
  planner.space().set_submap(0, 0, 1, Eigen::Isometry3d::Identity(), free_box());
  const auto second = planner.step(kSecond / 5, {1, 0, 1.5}, Vector3d::Zero(), 0);
  ASSERT_TRUE(second.has_value());
  EXPECT_EQ(second->reason, ReplanReason::retry);
  EXPECT_TRUE(second->accepted);
  EXPECT_LT((planner.trajectory()->states.back().position - Vector3d(10, 0, 1.5)).norm(), 1e-9);
}

// A goal beyond the map: plan to the known-free point closest to it.
TEST(Replanner, GoalInUnknownSpaceGoesToTheClosestKnownFreeSubgoal) {
  Replanner planner(fast_options());
  planner.space().set_submap(0, 0, 1, Eigen::Isometry3d::Identity(), free_box());
  planner.set_goal({30, 0, 1.5});
  const auto report = planner.step(0, {1, 0, 1.5}, Vector3d::Zero(), 0);
  ASSERT_TRUE(report.has_value());
  EXPECT_TRUE(report->to_subgoal);
  const auto& t = *planner.trajectory();
  EXPECT_TRUE(t.to_subgoal);
  EXPECT_GT(t.target.x(), 11.0);  // at the edge of the known space towards the goal
  EXPECT_LT(t.target.x(), 12.0);
  for (const auto& s : t.states)
    EXPECT_TRUE(planner.space().point_valid(s.position)) << s.position.transpose();
  // Near its end, it replans towards the goal as the map grows.
  planner.space().set_submap(1, 10, 1, Eigen::Isometry3d(Eigen::Translation3d(10, 0, 0)), free_box());
  const std::int64_t near_end = t.start_ns + static_cast<std::int64_t>((t.states.back().t - 1.0) * kSecond);
  const auto again = planner.step(near_end, t.at(near_end).position, t.at(near_end).velocity, 0);
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(again->reason, ReplanReason::subgoal_reached);
  EXPECT_GT(planner.trajectory()->target.x(), 21.0);
}

// Known space in an L round the side (a lawnmower's previous lane) comes nearest to the
// goal, but only by a long detour: the sub-goal is the direct step towards the goal.
TEST(Replanner, ASubgoalBehindALongDetourIsNotChosen) {
  Replanner planner(fast_options());
  FreeSpaceGrid::DenseVoxels l_shape =
      test::dense_box({0, -10, 0}, {130, 120, 30}, 0.1, [](const Vector3d&) { return false; });
  std::size_t i = 0;
  for (int z = 0; z < 30; ++z)
    for (int y = -10; y < 120; ++y)
      for (int x = 0; x < 130; ++x, ++i) {
        const double cx = (x + 0.5) * 0.1, cy = (y + 0.5) * 0.1;
        const bool leg = cx < 3 && cy < 12;  // from the start at (1, 10) down to y = 0
        const bool lane = cy < 2;            // and along y = 0 to x = 13
        if (!leg && !lane) l_shape.voxels[i] = FreeSpaceGrid::Voxel::unknown;
      }
  planner.space().set_submap(0, 0, 1, Eigen::Isometry3d::Identity(), l_shape);
  planner.set_goal({15, 10, 1.5});
  const auto report = planner.step(0, {1, 10, 1.5}, Vector3d::Zero(), 0);
  ASSERT_TRUE(report.has_value());
  ASSERT_TRUE(report->accepted);
  const Vector3d target = planner.trajectory()->target;
  EXPECT_LT(target.x(), 3.0) << target.transpose();  // in the leg, towards the goal
  EXPECT_GT(target.y(), 8.0) << target.transpose();
  EXPECT_LT((target - Vector3d(15, 10, 1.5)).norm(), 14.0 - 1.0);  // and closer by min_progress_m
}

// The same at a lawnmower's scale, from the end of a leg to a goal 30 m along the next
// lane: the previous lane's end is the known point nearest the goal, and its way round
// is within the allowance (0.5 of 30 m), but the sub-goal is where the vehicle is, at
// the edge of what it has seen towards the goal (seed 1 of the default mission flew
// 18 m back down the leg to the previous lane instead of along its own).
TEST(Replanner, AnExploringSubgoalWithoutADetourComesBeforeOneNearerTheGoalRoundTheSide) {
  Replanner planner(fast_options());
  FreeSpaceGrid::DenseVoxels l_shape =
      test::dense_box({0, 70, 0}, {120, 230, 30}, 0.1, [](const Vector3d&) { return false; });
  std::size_t i = 0;
  for (int z = 0; z < 30; ++z)
    for (int y = 70; y < 230; ++y)
      for (int x = 0; x < 120; ++x, ++i) {
        const double cx = (x + 0.5) * 0.1, cy = (y + 0.5) * 0.1;
        const bool leg = cx < 3 && cy < 22;  // from the start at (1, 20) down to y = 8
        const bool lane = cy < 10;           // and along the previous lane to x = 12
        if (!leg && !lane) l_shape.voxels[i] = FreeSpaceGrid::Voxel::unknown;
      }
  planner.space().set_submap(0, 0, 1, Eigen::Isometry3d::Identity(), l_shape);
  const Vector3d goal(31, 20, 1.5);
  planner.set_goal(goal);
  const auto report = planner.step(0, {1, 20, 1.5}, Vector3d::Zero(), 0);
  ASSERT_TRUE(report.has_value());
  ASSERT_TRUE(report->accepted);
  const Vector3d target = planner.trajectory()->target;
  EXPECT_GT(target.y(), 17.0) << target.transpose();  // at the leg's top, towards the goal
  EXPECT_LT((target - goal).norm(), 30.0 - 1.0);      // and closer by min_progress_m
}

// Flying through sub-goals: the continuation is planned before the trajectory starts
// braking to rest at its sub-goal, and it starts at the vehicle's speed.
TEST(Replanner, ContinuesASubgoalTrajectoryBeforeItBrakes) {
  Replanner planner(fast_options());
  planner.space().set_submap(0, 0, 1, Eigen::Isometry3d::Identity(), free_box());
  planner.set_goal({30, 0, 1.5});
  ASSERT_TRUE(planner.step(0, {1, 0, 1.5}, Vector3d::Zero(), 0).has_value());
  const PlannedTrajectory first = *planner.trajectory();
  ASSERT_TRUE(first.to_subgoal);
  double peak = 0, braking_t = 0;
  for (const auto& s : first.states) {
    if (s.velocity.norm() > peak - 1e-9) {
      peak = s.velocity.norm();
      braking_t = s.t;
    }
  }
  ASSERT_GT(peak, 2.5);
  planner.space().set_submap(1, 10, 1, Eigen::Isometry3d(Eigen::Translation3d(10, 0, 0)), free_box());
  const std::int64_t before_braking = first.start_ns + static_cast<std::int64_t>((braking_t - 1.0) * kSecond);
  const TrajectoryState now = first.at(before_braking);
  const auto next = planner.step(before_braking, now.position, now.velocity, now.yaw);
  ASSERT_TRUE(next.has_value());
  EXPECT_EQ(next->reason, ReplanReason::subgoal_reached);
  EXPECT_TRUE(next->accepted);
  const PlannedTrajectory& second = *planner.trajectory();
  EXPECT_GT(second.target.x(), 21.0);
  EXPECT_NEAR(second.states.front().velocity.norm(), now.velocity.norm(), 0.1);
  for (const auto& s : second.states) {
    if (s.t > 1.0) break;
    EXPECT_GT(s.velocity.norm(), 0.9 * now.velocity.norm()) << "at t " << s.t;
  }
}

// A fast vehicle heading for a wall, with its goal to the side: the new plan first
// brakes along its heading (its momentum carries it there anyway), rather than starting
// sideways from a standstill the vehicle is not in.
TEST(Replanner, AFastVehicleBrakesAlongItsHeadingBeforeTurning) {
  Replanner planner(fast_options());
  planner.space().set_submap(0, 0, 1, Eigen::Isometry3d::Identity(),
                             test::dense_box({0, -50, 0}, {120, 50, 30}, 0.1, [](const Vector3d& c) {
                               return std::abs(c.x() - 4.2) < 0.1 && std::abs(c.y()) < 2;  // a wall ahead
                             }));
  planner.set_goal({2, 4, 1.5});
  const Vector3d velocity(2.5, 0, 0);  // braking distance 1.1 m: short of the wall's margin
  ASSERT_TRUE(planner.step(0, {2, 0, 1.5}, velocity, 0).has_value());
  const auto& states = planner.trajectory()->states;
  EXPECT_GT(states.front().velocity.x(), 0.85 * 2.5);  // less what rounding the turn at its end takes
  const TrajectoryState after = planner.trajectory()->at(kSecond / 4);
  EXPECT_GT(after.position.x(), 2.4) << "the plan turned sideways at once";
  for (const auto& s : states) EXPECT_LT(s.position.x(), 4.2 - 0.1 - 0.3);  // never into the wall's margin
}

// A vehicle at (2, 0, 1.5) flying 2.7 m/s towards a wall across x = `face` (its
// braking distance at the trajectory's deceleration is 1.24 m) plans for a goal to the
// side: the first trajectory, with the hardest deceleration of its braking to rest.
struct WallEncounter {
  PlannedTrajectory trajectory;
  double hardest_braking = 0;  // by finite differences, until the first stop
  double farthest_x = 0;
  bool revalidated = false;  // the plan is valid just after it starts
};
WallEncounter fly_at_wall(double face) {
  Replanner planner(fast_options());
  planner.space().set_submap(0, 0, 1, Eigen::Isometry3d::Identity(),
                             test::dense_box({0, -50, 0}, {120, 50, 30}, 0.1, [face](const Vector3d& c) {
                               return c.x() > face && c.x() < face + 0.2 && std::abs(c.y()) < 2;
                             }));
  planner.set_goal({2, 4, 1.5});
  const Vector3d vehicle(2, 0, 1.5), velocity(2.7, 0, 0);
  EXPECT_FALSE(planner.space().segment_valid(vehicle, vehicle + Vector3d(1.24, 0, 0)));
  EXPECT_TRUE(planner.step(0, vehicle, velocity, 0).has_value());
  WallEncounter encounter;
  if (!planner.trajectory()) return encounter;
  encounter.trajectory = *planner.trajectory();
  const auto& states = encounter.trajectory.states;
  for (std::size_t i = 1; i < states.size() && states[i - 1].velocity.norm() > 1e-3; ++i) {
    const double dt = states[i].t - states[i - 1].t;
    encounter.hardest_braking =
        std::max(encounter.hardest_braking, ((states[i].velocity - states[i - 1].velocity) / dt).norm());
  }
  for (const auto& s : states) encounter.farthest_x = std::max(encounter.farthest_x, s.position.x());
  encounter.revalidated = planner.trajectory_valid(kSecond / 10);
  return encounter;
}

// The wall is seen closer than the braking distance plus the margin (its margin begins
// after about 1.15 m). The reference still starts at the vehicle's velocity and brakes
// a little harder than a_max, within the emergency deceleration, to stop where the
// robot's ball is still clear of the wall: a reference that stopped at once would ask
// for more than the vehicle can, and the vehicle, overshooting anyway, would then chase
// a plan that starts behind it (how the Table I flight of seed 19 hit a trunk). The
// braking stretch is not re-checked into a loop of replans.
TEST(Replanner, AWallInsideTheBrakingDistanceIsMetAtTheVehiclesVelocity) {
  constexpr double kFace = 3.55;
  const WallEncounter encounter = fly_at_wall(kFace);
  ASSERT_FALSE(encounter.trajectory.states.empty());
  EXPECT_NEAR(encounter.trajectory.states.front().velocity.x(), 2.7, 0.05);
  EXPECT_GT(encounter.hardest_braking, 3.0);
  EXPECT_LE(encounter.hardest_braking, ReplannerOptions{}.emergency_deceleration_mps2 * 1.01);
  EXPECT_LT(encounter.farthest_x, kFace - 0.35 + 0.05);  // the robot's ball clear, to a sample
  EXPECT_GT(encounter.trajectory.escape_until_s, 0.3);
  EXPECT_TRUE(encounter.revalidated);
}

// Closer still (seen 1.25 m ahead, 0.9 m to its margin: a trunk that came into view
// late, how the Table I flight of seed 9 hit one): braking at a_max would stop the
// centre at x 3.24, the body (0.25 m) into the face at 3.25; the emergency deceleration
// stops the body clear of it.
TEST(Replanner, AWallInsideTheEmergencyBrakingDistanceIsMetAtTheHardestBraking) {
  constexpr double kFace = 3.25;
  const WallEncounter encounter = fly_at_wall(kFace);
  ASSERT_FALSE(encounter.trajectory.states.empty());
  EXPECT_NEAR(encounter.trajectory.states.front().velocity.x(), 2.7, 0.05);
  EXPECT_LE(encounter.hardest_braking, ReplannerOptions{}.emergency_deceleration_mps2 * 1.01);
  EXPECT_LT(encounter.farthest_x, kFace - 0.25);  // the body (0.25 m) clear of the face
  EXPECT_GT(encounter.trajectory.escape_until_s, 0.3);
  EXPECT_TRUE(encounter.revalidated);
}

// An obstacle appears on the trajectory in a newer submap version: the trajectory is
// no longer valid, and the new one goes around it.
TEST(Replanner, ReplansWhenAnObstacleAppears) {
  Replanner planner(fast_options());
  planner.space().set_submap(0, 0, 1, Eigen::Isometry3d::Identity(), free_box());
  planner.set_goal({11, 0, 1.5});
  ASSERT_TRUE(planner.step(0, {1, 0, 1.5}, Vector3d::Zero(), 0).has_value());
  const Eigen::Vector2d pillar(6, 0);
  ASSERT_LT(clearance_to(*planner.trajectory(), pillar), 0.3);  // straight through it
  planner.space().set_submap(0, 0, 2, Eigen::Isometry3d::Identity(), free_box({pillar}));
  EXPECT_FALSE(planner.trajectory_valid(kSecond / 10));
  const auto report = planner.step(kSecond / 5, {1.1, 0, 1.5}, Vector3d::Zero(), 0);
  ASSERT_TRUE(report.has_value());
  EXPECT_EQ(report->reason, ReplanReason::invalid);
  EXPECT_TRUE(report->accepted);
  EXPECT_GT(clearance_to(*planner.trajectory(), pillar), 0.3 + 0.35);
  EXPECT_TRUE(planner.trajectory_valid(kSecond / 5));
}

// The replan for an obstacle far ahead starts where the reference is, at its velocity,
// not at the vehicle's estimate: a reference that jumped to the estimate and lost the
// speed across the path would make the vehicle brake for nothing.
TEST(Replanner, AReplanForAnObstacleAheadJoinsTheReferenceWithoutAStep) {
  Replanner planner(fast_options());
  planner.space().set_submap(0, 0, 1, Eigen::Isometry3d::Identity(), free_box());
  planner.set_goal({11, 0, 1.5});
  ASSERT_TRUE(planner.step(0, {1, 0, 1.5}, Vector3d::Zero(), 0).has_value());
  const std::int64_t now = 2 * kSecond;
  const TrajectoryState reference = planner.trajectory()->at(now);
  ASSERT_GT(reference.velocity.x(), 2.0);
  const Eigen::Vector2d pillar(reference.position.x() + 3.5, 0);
  planner.space().set_submap(0, 0, 2, Eigen::Isometry3d::Identity(), free_box({pillar}));
  // The vehicle lags 0.3 m behind its reference, slower and drifting sideways.
  const Vector3d estimate = reference.position + Vector3d(-0.3, 0.1, 0);
  const auto report = planner.step(now, estimate, Vector3d(1.8, 0.4, 0), 0);
  ASSERT_TRUE(report.has_value());
  ASSERT_EQ(report->reason, ReplanReason::invalid);
  ASSERT_TRUE(report->accepted);
  const TrajectoryState joined = planner.trajectory()->at(now);
  EXPECT_LT((joined.position - reference.position).norm(), 1e-6);
  EXPECT_LT((joined.velocity - reference.velocity).norm(), 0.1);
  EXPECT_GT(clearance_to(*planner.trajectory(), pillar), 0.3 + 0.35);
}

// The ablations of Table I. `never`: the planner believes its trajectory until the next
// periodic plan, as a system without re-checks would.
TEST(Replanner, NeverRevalidatingFliesOnThroughAnObstacleThatAppeared) {
  ReplannerOptions options = fast_options();
  options.revalidate = Revalidation::never;
  Replanner planner(options);
  planner.space().set_submap(0, 0, 1, Eigen::Isometry3d::Identity(), free_box());
  planner.set_goal({11, 0, 1.5});
  ASSERT_TRUE(planner.step(0, {1, 0, 1.5}, Vector3d::Zero(), 0).has_value());
  const Eigen::Vector2d pillar(6, 0);
  planner.space().set_submap(0, 0, 2, Eigen::Isometry3d::Identity(), free_box({pillar}));
  EXPECT_FALSE(planner.trajectory_valid(kSecond / 10));  // it is invalid, and not looked at
  EXPECT_FALSE(planner.step(kSecond / 5, {1.1, 0, 1.5}, Vector3d::Zero(), 0).has_value());
  EXPECT_LT(clearance_to(*planner.trajectory(), pillar), 0.3);
}

// `not_after_corrections`: a trajectory that a correction moved the submaps under is
// believed (anchoring alone must keep it safe), while `always` replaces it; the next plan
// is checked again.
TEST(Replanner, NotAfterCorrectionsBelievesOnlyTheTrajectoryACorrectionMovedTheMapUnder) {
  for (const Revalidation mode : {Revalidation::always, Revalidation::not_after_corrections}) {
    ReplannerOptions options = fast_options();
    options.revalidate = mode;
    Replanner planner(options);
    const Eigen::Vector2d pillar(6, 1);  // 1 m beside the straight way to the goal
    planner.space().set_submap(0, 0, 1, Eigen::Isometry3d::Identity(), free_box({pillar}));
    planner.set_goal({11, 0, 1.5});
    ASSERT_TRUE(planner.step(0, {1, 0, 1.5}, Vector3d::Zero(), 0).has_value());
    const std::uint64_t first_plan = planner.trajectory()->plan_id;
    // A correction moves the map 1 m sideways: the pillar now stands on the way.
    planner.set_submap_pose(0, Eigen::Isometry3d(Eigen::Translation3d(0, -1, 0)));
    ASSERT_FALSE(planner.trajectory_valid(kSecond / 10));
    const auto report = planner.step(kSecond / 5, {1.1, 0, 1.5}, Vector3d::Zero(), 0);
    if (mode == Revalidation::always) {
      ASSERT_TRUE(report.has_value()) << name_of(mode);
      EXPECT_EQ(report->reason, ReplanReason::invalid);
      continue;
    }
    EXPECT_FALSE(report.has_value());
    EXPECT_EQ(planner.trajectory()->plan_id, first_plan);
    planner.set_goal({11, 0.5, 1.5});  // the next plan goes round the pillar, and is checked
    ASSERT_TRUE(planner.step(2 * kSecond / 5, {1.2, 0, 1.5}, Vector3d::Zero(), 0).has_value());
    EXPECT_NE(planner.trajectory()->plan_id, first_plan);
    EXPECT_TRUE(planner.trajectory_valid(2 * kSecond / 5));
    // A trunk seen on the new way (the submap's frame is 1 m off W since the correction).
    const Vector3d on_the_way =
        planner.trajectory()->states[planner.trajectory()->states.size() * 3 / 5].position;
    planner.space().set_submap(0, 0, 2, Eigen::Isometry3d(Eigen::Translation3d(0, -1, 0)),
                               free_box({pillar, Eigen::Vector2d(on_the_way.x(), on_the_way.y() + 1)}));
    const auto recheck = planner.step(3 * kSecond / 5, {1.3, 0, 1.5}, Vector3d::Zero(), 0);
    ASSERT_TRUE(recheck.has_value());
    EXPECT_EQ(recheck->reason, ReplanReason::invalid);
  }
}

// A loop closure moves the map and the vehicle's estimate 0.8 m sideways; anchoring
// moves the trajectory with them. The trajectory as planned now runs through a pillar
// of the moved map; as anchored it is clear. The planner checks, and continues from,
// what the vehicle flies.
std::vector<TrajectoryState> shifted(std::vector<TrajectoryState> states, const Vector3d& by) {
  for (auto& s : states) s.position += by;
  return states;
}

TEST(Replanner, ChecksAndContinuesTheAnchoredTrajectoryAfterACorrection) {
  ReplannerOptions options = fast_options();
  options.subgoal_remaining_s = 1.5;  // at 1 s the 9 m trajectory is not yet near its end
  Replanner planner(options);
  const Eigen::Vector2d pillar(6, -0.9);
  planner.space().set_submap(0, 0, 1, Eigen::Isometry3d::Identity(), free_box({pillar}));
  planner.set_goal({10, 0, 1.5});
  ASSERT_TRUE(planner.step(0, {1, 0, 1.5}, Vector3d::Zero(), 0).has_value());
  const auto planned = *planner.trajectory();
  const Vector3d correction(0, 0.8, 0);
  planner.space().set_pose(0, Eigen::Isometry3d(Eigen::Translation3d(correction)));
  ASSERT_FALSE(planner.trajectory_valid(kSecond)) << "as planned, it crosses the moved pillar";

  EXPECT_FALSE(planner.set_anchored(planned.plan_id + 1, shifted(planned.states, correction)));
  ASSERT_TRUE(planner.set_anchored(planned.plan_id, shifted(planned.states, correction)));
  EXPECT_TRUE(planner.trajectory_valid(kSecond));
  const Vector3d vehicle = planned.at(kSecond).position + correction;
  EXPECT_FALSE(planner.step(kSecond, vehicle, planned.at(kSecond).velocity, 0).has_value());
  planner.set_goal({10, 0.8, 1.5});  // the mission's next goal: a new plan from where the vehicle is
  const std::int64_t later = kSecond + kSecond / 5;
  const Vector3d reference_now = planned.at(later).position + correction;
  const auto report = planner.step(later, reference_now, planned.at(later).velocity, 0);
  ASSERT_TRUE(report.has_value());
  EXPECT_EQ(report->reason, ReplanReason::new_goal);
  ASSERT_TRUE(report->accepted);
  EXPECT_LT((planner.trajectory()->states.front().position - reference_now).norm(), 1e-6)
      << "the new plan starts where the vehicle's reference is, not where it was planned";
}

// Anchoring moved the end 0.8 m from the goal: before the trajectory runs out, a new
// plan takes the vehicle to the goal itself.
TEST(Replanner, ReplansToTheGoalWhenAnchoringMovedTheEnd) {
  Replanner planner(fast_options());
  planner.space().set_submap(0, 0, 1, Eigen::Isometry3d::Identity(), free_box());
  const Vector3d goal(6, 0, 1.5);
  planner.set_goal(goal);
  ASSERT_TRUE(planner.step(0, {1, 0, 1.5}, Vector3d::Zero(), 0).has_value());
  const auto planned = *planner.trajectory();
  ASSERT_TRUE(planner.set_anchored(planned.plan_id, shifted(planned.states, {0, 0.8, 0})));
  const double end_s = planned.states.back().t;
  const auto near_end = static_cast<std::int64_t>((end_s - 1.0) * kSecond);
  const auto report = planner.step(near_end, planned.at(near_end).position + Vector3d(0, 0.8, 0),
                                   planned.at(near_end).velocity, 0);
  ASSERT_TRUE(report.has_value());
  EXPECT_EQ(report->reason, ReplanReason::end_moved);
  EXPECT_TRUE(report->accepted);
  EXPECT_LT((planner.trajectory()->states.back().position - goal).norm(), 1e-9);
}

// After a correction an older submap puts a trunk next to the vehicle, whose own
// position the newest submap has not seen (the camera looks ahead): the plan moves out
// to the nearest valid point and goes on, instead of hovering on a blocked start.
TEST(Replanner, ABlockedStartMovesOutInsteadOfHovering) {
  Replanner planner(fast_options());
  planner.space().set_submap(0, 0, 1, Eigen::Isometry3d::Identity(), free_box({{3, 0.5}}));
  planner.space().set_submap(
      1, 30, 1, Eigen::Isometry3d::Identity(),
      test::dense_box({34, -50, 0}, {120, 50, 30}, 0.1, [](const Vector3d&) { return false; }));
  planner.set_goal({10, 0, 1.5});
  const Vector3d vehicle(3, -0.1, 1.5);
  ASSERT_FALSE(planner.space().escape_point(vehicle, 0.0).has_value());
  const auto report = planner.step(0, vehicle, Vector3d::Zero(), 0);
  ASSERT_TRUE(report.has_value());
  EXPECT_EQ(report->outcome, PlanOutcome::solved);
  EXPECT_FALSE(planner.trajectory()->holding);
  EXPECT_LT((planner.trajectory()->states.front().position - vehicle).norm(), 1e-9);
  EXPECT_LT((planner.trajectory()->states.back().position - Vector3d(10, 0, 1.5)).norm(), 1e-9);
  EXPECT_TRUE(planner.trajectory_valid(kSecond / 10)) << "the escape is not re-checked into a loop";
}

// Drift put the goal next to a trunk, 1.4 m ahead: no reachable point is a whole metre
// closer, but half the way is, and the vehicle gets within a mission's tolerance.
TEST(Replanner, ApproachesAGoalThatDriftPutNextToATrunk) {
  Replanner planner(fast_options());
  planner.space().set_submap(0, 0, 1, Eigen::Isometry3d::Identity(), free_box({{6.45, 0}}));
  const Vector3d goal(6.0, 0, 1.5), start(4.6, 0, 1.5);
  ASSERT_FALSE(planner.space().point_valid(goal));
  planner.set_goal(goal);
  const auto report = planner.step(0, start, Vector3d::Zero(), 0);
  ASSERT_TRUE(report.has_value());
  EXPECT_EQ(report->outcome, PlanOutcome::solved);
  EXPECT_TRUE(planner.trajectory()->to_subgoal);
  EXPECT_LT((planner.trajectory()->states.back().position - goal).norm(), 0.7);
}

// A wall with a gap for y > 3, a goal behind it, and a sampling planner that finds
// nothing within its budget (one iteration): the reachability flood's own lattice path
// to the reachable point closest to the goal is shortened and flown.
TEST(Replanner, FliesTheFloodsLatticePathWhenTheSamplingPlannerFindsNone) {
  ReplannerOptions o = fast_options();
  o.path.iterations = 1;
  o.subgoal_attempts = 1;
  Replanner planner(o);
  planner.space().set_submap(0, 0, 1, Eigen::Isometry3d::Identity(),
                             test::dense_box({0, -50, 0}, {120, 50, 30}, 0.1, [](const Vector3d& c) {
                               return std::abs(c.x() - 6) < 0.15 && c.y() < 3;  // a wall, open for y > 3
                             }));
  const Vector3d goal(10, 0, 1.5);
  planner.set_goal(goal);
  const auto report = planner.step(0, {1, 0.2, 1.4}, Vector3d::Zero(), 0.7);
  ASSERT_TRUE(report.has_value());
  EXPECT_EQ(report->outcome, PlanOutcome::solved);
  EXPECT_TRUE(report->to_subgoal);
  const PlannedTrajectory& trajectory = *planner.trajectory();
  EXPECT_GT(trajectory.target.x(), 6.5) << "behind the wall";
  double highest_y = 0;
  for (std::size_t i = 1; i < trajectory.states.size(); ++i) {
    EXPECT_TRUE(
        planner.space().segment_valid(trajectory.states[i - 1].position, trajectory.states[i].position));
    highest_y = std::max(highest_y, trajectory.states[i].position.y());
  }
  EXPECT_GT(highest_y, 3) << "through the gap";
}

// Nothing is found (a closed wall right ahead, the goal behind it, nothing reachable
// a metre closer): hover where the vehicle is and retry later.
TEST(Replanner, NoSolutionHovers) {
  ReplannerOptions o = fast_options();
  o.path.iterations = 1;
  Replanner planner(o);
  planner.space().set_submap(0, 0, 1, Eigen::Isometry3d::Identity(), closed_wall_at_x6());
  planner.set_goal({10, 0, 1.5});
  const Vector3d position(5.3, 0.2, 1.4);
  const auto report = planner.step(0, position, Vector3d::Zero(), 0.7);
  ASSERT_TRUE(report.has_value());
  EXPECT_EQ(report->outcome, PlanOutcome::no_solution);
  ASSERT_TRUE(planner.trajectory().has_value());
  EXPECT_TRUE(planner.trajectory()->holding);
  for (const auto& s : planner.trajectory()->states) {
    EXPECT_EQ(s.position, position);
    EXPECT_EQ(s.velocity, Vector3d::Zero());
    EXPECT_NEAR(s.yaw, 0.7, 1e-12);
  }
  EXPECT_FALSE(planner.step(kSecond / 10, position, Vector3d::Zero(), 0.7).has_value());
  const auto retry = planner.step(kSecond, position, Vector3d::Zero(), 0.7);
  ASSERT_TRUE(retry.has_value());
  EXPECT_EQ(retry->reason, ReplanReason::retry);
}

// A new goal that finds no plan while the vehicle is under way (the goal behind a closed
// wall, nothing reachable a metre closer): the vehicle flies on along the old trajectory,
// braking to rest at its end, instead of stopping at once, and the new goal is retried.
TEST(Replanner, ANewGoalWithoutAPlanFliesOnAndIsRetried) {
  Replanner planner(fast_options());
  planner.space().set_submap(0, 0, 1, Eigen::Isometry3d::Identity(), closed_wall_at_x6());
  planner.set_goal({5.3, 0.2, 1.4});
  ASSERT_TRUE(planner.step(0, {2, 0.2, 1.4}, Vector3d::Zero(), 0)->accepted);
  const PlannedTrajectory flown = *planner.trajectory();
  const std::int64_t now = kSecond;
  const TrajectoryState state = flown.at(now);
  ASSERT_GT(state.velocity.norm(), 1.0);
  planner.set_goal({10, 0, 1.5});
  const auto report = planner.step(now, state.position, state.velocity, state.yaw);
  ASSERT_TRUE(report.has_value());
  EXPECT_EQ(report->reason, ReplanReason::new_goal);
  EXPECT_EQ(report->outcome, PlanOutcome::no_solution);
  EXPECT_FALSE(report->accepted);
  EXPECT_EQ(planner.trajectory()->plan_id, flown.plan_id);
  EXPECT_FALSE(planner.trajectory()->holding);
  const TrajectoryState soon = flown.at(now + kSecond / 10);
  EXPECT_FALSE(planner.step(now + kSecond / 10, soon.position, soon.velocity, soon.yaw).has_value());
  const TrajectoryState later = flown.at(now + kSecond * 6 / 10);
  const auto retry = planner.step(now + kSecond * 6 / 10, later.position, later.velocity, later.yaw);
  ASSERT_TRUE(retry.has_value());
  EXPECT_EQ(retry->reason, ReplanReason::retry);
}

// A known-free goal behind a closed wall: the reachable point closest to it instead.
TEST(Replanner, UnreachableGoalGoesToTheClosestReachablePoint) {
  Replanner planner(fast_options());
  planner.space().set_submap(0, 0, 1, Eigen::Isometry3d::Identity(), closed_wall_at_x6());
  planner.set_goal({10, 0, 1.5});
  const auto report = planner.step(0, {1, 0.2, 1.4}, Vector3d::Zero(), 0);
  ASSERT_TRUE(report.has_value());
  EXPECT_EQ(report->outcome, PlanOutcome::solved);
  EXPECT_TRUE(report->to_subgoal);
  EXPECT_EQ(report->attempts, 2);  // the goal (no way through), then the sub-goal
  const Vector3d target = planner.trajectory()->target;
  EXPECT_LT(target.x(), 6 - 0.15 - 0.35);
  EXPECT_GT(target.x(), 6 - 0.15 - 0.35 - 0.5);
}

// Nothing known lies closer to the goal: turn towards it to look.
TEST(Replanner, TurnsToLookWhenNothingKnownGetsCloser) {
  Replanner planner(fast_options());
  planner.space().set_submap(0, 0, 1, Eigen::Isometry3d::Identity(), free_box());
  planner.set_goal({-20, 0, 1.5});  // behind: nothing observed there
  const auto report = planner.step(0, {1, 0, 1.5}, Vector3d::Zero(), 0);
  ASSERT_TRUE(report.has_value());
  EXPECT_TRUE(report->turned_to_look);
  EXPECT_NEAR(std::abs(planner.trajectory()->states.back().yaw), M_PI, 1e-9);
}

// Stereo at take-off, facing open sky (the default mission's seed 6): free space is
// known only below the camera and from 1.6 m ahead, out of reach of the vehicle zone,
// and the vehicle already looks at the goal, so turning shows nothing new. It creeps a
// lattice step or more closer inside its zone, where the camera then sees more,
// instead of hovering until the goal times out.
TEST(Replanner, AVehicleAtRestLookingAtTheGoalCreepsCloserWhenNothingKnownIsAMetreCloser) {
  const ReplannerOptions options = fast_options();
  Replanner planner(options);
  planner.space().set_submap(
      0, 0, 1, Eigen::Isometry3d::Identity(),
      test::dense_box({16, -50, 0}, {120, 50, 12}, 0.1, [](const Vector3d&) { return false; }));
  const Vector3d goal(30, 0, 1.5), position(0, 0, 1.5);
  planner.set_goal(goal);
  const auto report = planner.step(0, position, Vector3d::Zero(), 0);
  ASSERT_TRUE(report.has_value());
  EXPECT_FALSE(report->turned_to_look);
  EXPECT_EQ(report->outcome, PlanOutcome::solved);
  const PlannedTrajectory& t = *planner.trajectory();
  EXPECT_FALSE(t.holding);
  EXPECT_TRUE(t.to_subgoal);
  const double progress = (position - goal).norm() - (t.target - goal).norm();
  EXPECT_GE(progress, options.subgoal_lattice_m - 1e-9);
  EXPECT_LE((t.target - position).norm(), options.space.vehicle_zone_m + 1e-9);
  for (const auto& s : t.states)
    EXPECT_TRUE(planner.space().point_valid(s.position)) << s.position.transpose();
}

TEST(Replanner, UsesTheCovisibleSubsetOnly) {
  ReplannerOptions o = fast_options();
  o.max_covisibility_edges = 2;
  Replanner planner(o);
  planner.space().set_submap(0, 0, 1, Eigen::Isometry3d::Identity(), free_box());
  planner.space().set_submap(1, 10, 1, Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0)), free_box());
  for (std::uint64_t k = 0; k < 20; ++k) planner.covisibility().add_edge(k, k + 1);
  planner.set_current_keyframe(20);
  planner.set_goal({5, 0, 1.5});
  const auto report = planner.step(0, {1, 0, 1.5}, Vector3d::Zero(), 0);
  ASSERT_TRUE(report.has_value());
  EXPECT_EQ(report->submaps_in_subset, 1u);
  EXPECT_EQ(planner.space().selected(), std::vector<std::uint64_t>{1});
  // The trajectory names K, the keyframes it was checked in: anchoring ties it to them.
  ASSERT_TRUE(planner.trajectory().has_value());
  EXPECT_EQ(planner.trajectory()->keyframes, (std::vector<std::uint64_t>{18, 19, 20}));
}

}  // namespace
}  // namespace canopy::planner
