#include "canopy/planner/trajectory_generator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace canopy::planner {
namespace {

using Eigen::Vector3d;

const auto kAlwaysValid = [](const Vector3d&, const Vector3d&) { return true; };

struct Extremes {
  double speed = 0, acceleration = 0, finite_difference_acceleration = 0;
};

Extremes extremes(const std::vector<TrajectoryState>& states) {
  Extremes e;
  for (std::size_t i = 0; i < states.size(); ++i) {
    e.speed = std::max(e.speed, states[i].velocity.norm());
    e.acceleration = std::max(e.acceleration, states[i].acceleration.norm());
    if (i > 0) {
      const double dt = states[i].t - states[i - 1].t;
      if (dt > 1e-9)
        e.finite_difference_acceleration = std::max(
            e.finite_difference_acceleration, ((states[i].velocity - states[i - 1].velocity) / dt).norm());
    }
  }
  return e;
}

// A zig-zag through a forest: every sample within v_max and a_max (+1 %), also by
// finite differences of the velocities; starts at the start, ends at rest at the goal.
TEST(MakeTrajectory, RespectsSpeedAndAccelerationLimits) {
  const std::vector<Vector3d> path{{0, 0, 1.5}, {8, 3, 1.5}, {10, -4, 2.0}, {20, -4, 2.0}, {22, 6, 1.5}};
  TrajectoryOptions o;
  o.v_max = 3;
  o.a_max = 2;
  const auto states = make_trajectory(path, 0, 0, o, kAlwaysValid);
  ASSERT_GT(states.size(), 10u);
  const Extremes e = extremes(states);
  EXPECT_LE(e.speed, o.v_max * 1.01);
  EXPECT_GT(e.speed, o.v_max * 0.95);  // the long straight reaches the limit
  EXPECT_LE(e.acceleration, o.a_max * 1.01);
  EXPECT_LE(e.finite_difference_acceleration, o.a_max * 1.01);
  EXPECT_LT((states.front().position - path.front()).norm(), 1e-9);
  EXPECT_LT((states.back().position - path.back()).norm(), 1e-9);
  EXPECT_EQ(states.back().velocity.norm(), 0.0);
  for (std::size_t i = 1; i < states.size(); ++i) {
    EXPECT_NEAR(states[i].t - states[i - 1].t, o.dt_s, 1e-9 + (i + 1 == states.size() ? o.dt_s : 0));
    // Consecutive states no farther apart than v_max · dt.
    EXPECT_LE((states[i].position - states[i - 1].position).norm(), o.v_max * o.dt_s * 1.01);
  }
}

// Yaw turns from the vehicle's yaw towards the direction of travel within the rate
// limit, then follows it.
TEST(MakeTrajectory, YawFollowsTheDirectionOfTravel) {
  const std::vector<Vector3d> path{{0, 0, 1}, {0, 10, 1}};
  TrajectoryOptions o;
  o.yaw_rate_max = 1.5;
  const auto states = make_trajectory(path, 0, 0.3, o, kAlwaysValid);
  EXPECT_NEAR(states.front().yaw, 0.3, 1e-12);
  for (std::size_t i = 1; i < states.size(); ++i) {
    EXPECT_LE(std::abs(states[i].yaw - states[i - 1].yaw), o.yaw_rate_max * o.dt_s + 1e-12);
    if (states[i].t > (std::numbers::pi / 2 - 0.3) / o.yaw_rate_max + o.dt_s) {
      EXPECT_NEAR(states[i].yaw, std::numbers::pi / 2, 1e-9) << states[i].t;
    }
  }
  // A straight line stays exactly on the line.
  for (const auto& s : states) EXPECT_NEAR(s.position.x(), 0, 1e-12);
}

// Towards a point to look at (the next lane's goal round a corner), the heading turns
// from the direction of travel by at most look_towards_max_rad, so the camera sees
// round the corner while the way ahead stays in view; a point behind leaves the heading
// along travel (no side to turn to).
TEST(MakeTrajectory, YawTurnsTowardsTheLookPointWithinTheLimit) {
  const std::vector<Vector3d> lane{{0, 0, 1.5}, {20, 0, 1.5}};
  TrajectoryOptions o;
  o.look_towards_max_rad = 0.5;
  const auto states = make_trajectory(lane, 0, 0, o, kAlwaysValid, Vector3d(24, 10, 1.5));
  double largest_turn = 0;
  for (const auto& s : states) {
    EXPECT_LE(s.yaw, o.look_towards_max_rad + 1e-12) << s.t;  // travel is along x: yaw 0
    EXPECT_GE(s.yaw, 0) << s.t;                               // towards the look point, left
    largest_turn = std::max(largest_turn, s.yaw);
  }
  EXPECT_NEAR(largest_turn, o.look_towards_max_rad, 1e-9);  // the look point ends 68° off travel
  // Near the start the point is 27° off travel: the heading points straight at it.
  const auto early = std::find_if(states.begin(), states.end(), [](const auto& s) { return s.t > 1.0; });
  EXPECT_NEAR(early->yaw, std::atan2(10 - early->position.y(), 24 - early->position.x()), 1e-9);
  for (const auto& s : make_trajectory(lane, 0, 0, o, kAlwaysValid, Vector3d(-10, 0, 1.5)))
    EXPECT_NEAR(s.yaw, 0, 1e-12) << s.t;
  o.look_towards_max_rad = 0;
  for (const auto& s : make_trajectory(lane, 0, 0, o, kAlwaysValid, Vector3d(24, 10, 1.5)))
    EXPECT_NEAR(s.yaw, 0, 1e-12) << s.t;
}

TEST(MakeTrajectory, StartsAtTheGivenSpeed) {
  const std::vector<Vector3d> path{{0, 0, 1}, {30, 0, 1}};
  const auto states = make_trajectory(path, 2.0, 0, {}, kAlwaysValid);
  EXPECT_NEAR(states.front().velocity.x(), 2.0, 1e-9);
}

// On a straight path the whole acceleration limit goes to speeding up and braking (no
// lateral part to share it with): the vehicle stops within v²/(2·a) of the end, a
// third shorter than with a_max/√2.
TEST(MakeTrajectory, AcceleratesAndBrakesWithAllOfAMaxOnStraights) {
  TrajectoryOptions o;
  o.v_max = 3;
  o.a_max = 3;
  const std::vector<Vector3d> path{{0, 0, 1}, {30, 0, 1}};
  const auto states = make_trajectory(path, 0, 0, o, kAlwaysValid);
  const double a = straight_line_deceleration(o);
  EXPECT_NEAR(a, 0.98 * o.a_max, 1e-12);
  EXPECT_NEAR(states[1].acceleration.x(), a, 0.02 * a);
  EXPECT_LE(extremes(states).acceleration, o.a_max * 1.01);
  double braking_from = 0;  // where the speed starts to fall
  for (std::size_t i = 1; i < states.size(); ++i)
    if (states[i].velocity.x() < o.v_max - 1e-6 && states[i - 1].velocity.x() >= o.v_max - 1e-6)
      braking_from = states[i - 1].position.x();
  EXPECT_NEAR(30 - braking_from, o.v_max * o.v_max / (2 * a), 0.2);  // about a sample
}

double closest_to(const std::vector<TrajectoryState>& states, const Vector3d& point) {
  double closest = 1e9;
  for (const auto& s : states) closest = std::min(closest, (s.position - point).norm());
  return closest;
}

// Where the blends are not valid, the polyline is flown: its corners at the speed of a
// circle that passes corner_deviation_m from them (a junction speed), exactly through
// them, and at rest with corner_deviation_m 0.
TEST(MakeTrajectory, FallsBackToThePolylineWhenNoBlendIsValid) {
  const std::vector<Vector3d> path{{0, 0, 1}, {5, 0, 1}, {5, 5, 1}};
  // The parabola from 1.5 m before a right angle to 1.5 m after passes 1.5·sin 45° / 2
  // from the corner.
  EXPECT_NEAR(closest_to(make_trajectory(path, 0, 0, {}, kAlwaysValid), path[1]), 1.5 * std::sqrt(0.5) / 2,
              0.02);
  auto never = [](const Vector3d&, const Vector3d&) { return false; };
  TrajectoryOptions o;
  o.corner_deviation_m = 0.05;
  const auto polyline = make_trajectory(path, 0, 0, o, never);
  // The circle tangent to both sides of a 90° corner 5 cm from it: r = 0.05 (√2 + 1) m.
  const double a_lateral = 0.98 * o.a_max / std::sqrt(2.0);
  const double junction = std::sqrt(a_lateral * 0.05 * (std::sqrt(2.0) + 1));
  auto on_first = [](const Vector3d& p) { return std::abs(p.y()) < 1e-9; };
  auto on_second = [](const Vector3d& p) { return std::abs(p.x() - 5) < 1e-9; };
  double corner_speed = -1;
  for (std::size_t i = 0; i < polyline.size(); ++i) {
    const auto& s = polyline[i];
    EXPECT_TRUE(on_first(s.position) || on_second(s.position)) << s.position.transpose();
    if ((s.position - path[1]).norm() < 1e-9) corner_speed = s.velocity.norm();
    EXPECT_LE(s.acceleration.norm(), o.a_max * 1.01);  // no feed-forward of the corner's spike
    if (i == 0) continue;
    // The chords between states (what the controller follows) stay on the polyline:
    // a state sits exactly on the corner, none cuts it.
    const Vector3d &a = polyline[i - 1].position, &b = s.position;
    EXPECT_TRUE((on_first(a) && on_first(b)) || (on_second(a) && on_second(b)))
        << a.transpose() << " -> " << b.transpose();
    EXPECT_GT(s.t, polyline[i - 1].t);
  }
  EXPECT_NEAR(corner_speed, junction, 0.05 * junction);
  o.corner_deviation_m = 0;
  double stop_speed = 1e9;
  for (const auto& s : make_trajectory(path, 0, 0, o, never))
    if ((s.position - path[1]).norm() < 0.05) stop_speed = std::min(stop_speed, s.velocity.norm());
  EXPECT_LT(stop_speed, 1e-9);
}

// Each corner gets the longest valid blend: a corner whose inside is blocked (a trunk
// the path turns around) stays tight, and the next one is still rounded in full and
// flown through faster than a sharp corner's junction speed.
TEST(MakeTrajectory, RoundsEachCornerAsFarAsItsOwnClearanceAllows) {
  const std::vector<Vector3d> path{{0, 0, 1}, {5, 0, 1}, {5, 5, 1}, {10, 5, 1}};
  auto blocked = [](const Vector3d& p) { return p.x() > 3.6 && p.x() < 4.98 && p.y() > 0.02 && p.y() < 1.4; };
  auto valid = [&](const Vector3d& a, const Vector3d& b) {
    return !blocked(a) && !blocked(b) && !blocked(0.5 * (a + b));
  };
  const auto states = make_trajectory(path, 0, 0, {}, valid);
  EXPECT_LT(closest_to(states, path[1]), 0.05);
  EXPECT_NEAR(closest_to(states, path[2]), 1.5 * std::sqrt(0.5) / 2, 0.02);
  for (std::size_t i = 1; i < states.size(); ++i)
    EXPECT_TRUE(valid(states[i - 1].position, states[i].position)) << states[i].position.transpose();
  auto slowest_near = [](const std::vector<TrajectoryState>& flown, const Vector3d& corner) {
    double slowest = 1e9;
    for (const auto& s : flown)
      if ((s.position - corner).norm() < 1.5) slowest = std::min(slowest, s.velocity.norm());
    return slowest;
  };
  TrajectoryOptions sharp;
  sharp.corner_blend_m = 0;
  EXPECT_GT(slowest_near(states, path[2]),
            2 * slowest_near(make_trajectory(path, 0, 0, sharp, valid), path[2]));
}

// A corner on the margin of the trunk it turns around (as an optimal path leaves it, a
// few centimetres from the voxels inside the turn): every blend cuts into the margin, so
// the corner is moved out along its bisector to where the longest blend rounds it, and
// it is flown at more than twice a sharp corner's junction speed, every chord valid.
TEST(MakeTrajectory, ACornerOnATrunksMarginIsMovedOutToBeRounded) {
  const std::vector<Vector3d> path{{0, 0, 1}, {5, 0, 1}, {5, 5, 1}};
  auto blocked = [](const Vector3d& p) { return p.x() > 4.0 && p.x() < 4.98 && p.y() > 0.02 && p.y() < 1.0; };
  auto valid = [&](const Vector3d& a, const Vector3d& b) {
    for (int k = 0; k <= 40; ++k)
      if (blocked(a + (b - a) * (k / 40.0))) return false;
    return true;
  };
  auto slowest_near_corner = [&](const std::vector<TrajectoryState>& flown) {
    double slowest = 1e9;
    for (const auto& s : flown)
      if ((s.position - path[1]).norm() < 1.0) slowest = std::min(slowest, s.velocity.norm());
    return slowest;
  };
  const auto states = make_trajectory(path, 0, 0, {}, valid);
  for (std::size_t i = 1; i < states.size(); ++i)
    EXPECT_TRUE(valid(states[i - 1].position, states[i].position)) << states[i].position.transpose();
  TrajectoryOptions sharp;
  sharp.corner_blend_m = 0;
  EXPECT_GT(slowest_near_corner(states), 2 * slowest_near_corner(make_trajectory(path, 0, 0, sharp, valid)));
  EXPECT_LT((states.back().position - path.back()).norm(), 1e-9);  // the ends stay where they were
}

TEST(MakeTrajectory, RejectsDegeneratePathsAndOptions) {
  EXPECT_THROW(make_trajectory({{1, 1, 1}, {1, 1, 1}}, 0, 0, {}, kAlwaysValid), std::invalid_argument);
  TrajectoryOptions o;
  o.v_max = 0;
  EXPECT_THROW(make_trajectory({{0, 0, 1}, {1, 0, 1}}, 0, 0, o, kAlwaysValid), std::invalid_argument);
  TrajectoryOptions negative_deviation;
  negative_deviation.corner_deviation_m = -0.1;
  std::string error;
  EXPECT_FALSE(negative_deviation.IsValid(&error));
  EXPECT_NE(error.find("corner_deviation_m"), std::string::npos) << error;
}

TEST(TurnInPlace, TurnsTheShortWayAtTheRate) {
  const auto states = turn_in_place({1, 2, 3}, 3.0, -3.0, 1.0, 0.05);
  EXPECT_NEAR(states.back().yaw - states.front().yaw, 2 * std::numbers::pi - 6.0, 1e-9);
  for (std::size_t i = 1; i < states.size(); ++i)
    EXPECT_LE(std::abs(states[i].yaw - states[i - 1].yaw), 0.05 + 1e-9);
  for (const auto& s : states) EXPECT_EQ(s.position, Vector3d(1, 2, 3));
}

}  // namespace
}  // namespace canopy::planner
