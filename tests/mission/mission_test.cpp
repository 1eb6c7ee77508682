#include "canopy/mission/mission.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace canopy::mission {
namespace {

using Eigen::Vector3d;

TEST(Lawnmower, LanesAlternateAcrossTheArea) {
  LawnmowerOptions o;
  o.length_m = 40;
  o.width_m = 20;
  o.lane_spacing_m = 10;
  const auto goals = lawnmower(o);
  const std::vector<Vector3d> expected{
      {40, 0, 1.5}, {40, 10, 1.5}, {0, 10, 1.5}, {0, 20, 1.5}, {40, 20, 1.5}};
  ASSERT_EQ(goals.size(), expected.size());
  for (std::size_t i = 0; i < goals.size(); ++i) EXPECT_EQ(goals[i], expected[i]) << i;
}

// The modified pattern goes back over the previous lane after every lane.
TEST(Lawnmower, ModifiedRevisitsThePreviousLane) {
  LawnmowerOptions o;
  o.length_m = 40;
  o.width_m = 20;
  o.lane_spacing_m = 10;
  const auto goals = lawnmower_modified(o);
  const std::vector<Vector3d> expected{{40, 0, 1.5}, {40, 10, 1.5}, {0, 10, 1.5}, {20, 0, 1.5},
                                       {0, 20, 1.5}, {40, 20, 1.5}, {20, 10, 1.5}};
  ASSERT_EQ(goals.size(), expected.size());
  for (std::size_t i = 0; i < goals.size(); ++i) EXPECT_EQ(goals[i], expected[i]) << i;
  double plain = 0, modified = 0;
  const auto p = lawnmower(o);
  for (std::size_t i = 1; i < p.size(); ++i) plain += (p[i] - p[i - 1]).norm();
  for (std::size_t i = 1; i < goals.size(); ++i) modified += (goals[i] - goals[i - 1]).norm();
  EXPECT_GT(modified, plain);  // the paper: 2364 m against 1870 m
}

TEST(OutAndBack, EightyMetresOutBackAndOutAgain) {
  const auto goals = out_and_back({});
  ASSERT_EQ(goals.size(), 12u);  // 3 legs × 4 goals of 20 m
  EXPECT_LT((goals[3] - Vector3d(80, 0, 1.5)).norm(), 1e-9);
  EXPECT_LT((goals[7] - Vector3d(0, 0, 1.5)).norm(), 1e-9);
  EXPECT_LT((goals[11] - Vector3d(80, 0, 1.5)).norm(), 1e-9);
  for (std::size_t i = 1; i < goals.size(); ++i) EXPECT_LE((goals[i] - goals[i - 1]).norm(), 20 + 1e-9);
}

TEST(GoalHeading, IsTheWayOnPastTheGoalAndAtTheLastTheWayIn) {
  const auto goals = lawnmower({.length_m = 30, .width_m = 10, .lane_spacing_m = 10});
  ASSERT_EQ(goals.size(), 3u);                                                   // (30, 0), (30, 10), (0, 10)
  EXPECT_NEAR(goal_heading(goals, 0, Vector3d::Zero()), M_PI / 2, 1e-12);        // on across the lanes
  EXPECT_NEAR(std::abs(goal_heading(goals, 1, Vector3d::Zero())), M_PI, 1e-12);  // on along lane 2
  EXPECT_NEAR(std::abs(goal_heading(goals, 2, Vector3d::Zero())), M_PI, 1e-12);  // as approached
  const std::vector<Vector3d> single{{0, 5, 1.5}};
  EXPECT_NEAR(goal_heading(single, 0, {0, 0, 1.5}), M_PI / 2, 1e-12);  // from the vehicle
  EXPECT_EQ(goal_heading(single, 0, {0, 5, 0}), 0.0);                  // straight below it
  EXPECT_THROW(goal_heading(single, 1, Vector3d::Zero()), std::out_of_range);
}

TEST(MissionTracker, ReachesGoalsInOrderWithinTolerance) {
  MissionTracker t({{10, 0, 1.5}, {10, 10, 1.5}}, {});
  auto p = t.update(0, {0, 0, 1.5}, 0);
  EXPECT_TRUE(p.goal_changed);
  EXPECT_EQ(p.goal, 0u);
  p = t.update(1, {8.5, 0, 1.5}, 0);  // 1.5 m away: not yet
  EXPECT_FALSE(p.goal_changed);
  EXPECT_EQ(p.reached, 0u);
  p = t.update(2, {9.5, 0.3, 1.5}, 0);
  EXPECT_TRUE(p.goal_changed);
  EXPECT_EQ(p.goal, 1u);
  EXPECT_EQ(p.reached, 1u);
  p = t.update(3, {10, 9.2, 1.6}, 0);
  EXPECT_EQ(p.state, MissionState::completed);
  EXPECT_EQ(p.reached, 2u);
  EXPECT_EQ(p.message, "2 of 2 goals reached");
  EXPECT_EQ(t.update(4, {0, 0, 0}, 5).state, MissionState::completed);  // ended stays ended
}

TEST(MissionTracker, GoalsBeforeTheLastArePassedWithinThePassRadius) {
  MissionOptions o;
  o.pass_radius_m = 3;
  MissionTracker t({{10, 0, 1.5}, {10, 10, 1.5}}, o);
  t.update(0, {0, 0, 1.5}, 0);
  EXPECT_FALSE(t.update(1, {6.5, 0, 1.5}, 0).goal_changed);  // 3.5 m away
  auto p = t.update(2, {7.5, 0.2, 1.5}, 0);                  // 2.5 m: passed, on to the last
  EXPECT_TRUE(p.goal_changed);
  EXPECT_EQ(p.reached, 1u);
  EXPECT_EQ(t.update(3, {10, 7.5, 1.5}, 0).state, MissionState::running);  // the last needs tolerance_m
  EXPECT_EQ(t.update(4, {10, 9.2, 1.5}, 0).state, MissionState::completed);
  o.pass_radius_m = -1;
  EXPECT_THROW(MissionTracker({{1, 0, 0}}, o), std::invalid_argument);
}

TEST(MissionTracker, ACollisionFailsTheMission) {
  MissionTracker t({{10, 0, 1.5}}, {});
  t.update(0, {0, 0, 1.5}, 0);
  const auto p = t.update(1, {1, 0, 1.5}, 1);
  EXPECT_EQ(p.state, MissionState::failed);
  EXPECT_NE(p.message.find("collision"), std::string::npos);
}

TEST(MissionTracker, TimeoutsSkipOrFail) {
  MissionOptions o;
  o.goal_timeout_s = 10;
  MissionTracker skip({{10, 0, 1.5}, {20, 0, 1.5}}, o);
  skip.update(0, {0, 0, 1.5}, 0);
  auto p = skip.update(11, {0, 0, 1.5}, 0);
  EXPECT_EQ(p.state, MissionState::running);
  EXPECT_EQ(p.goal, 1u);
  EXPECT_TRUE(p.goal_changed);
  p = skip.update(12, {20, 0, 1.5}, 0);
  EXPECT_EQ(p.state, MissionState::failed);
  EXPECT_EQ(p.message, "1 of 2 goals reached, 1 timed out");
  o.on_timeout = OnTimeout::fail;
  MissionTracker strict({{10, 0, 1.5}, {20, 0, 1.5}}, o);
  strict.update(0, {0, 0, 1.5}, 0);
  EXPECT_EQ(strict.update(11, {0, 0, 1.5}, 0).state, MissionState::failed);
}

TEST(MissionTracker, RejectsBadGoalsAndOptions) {
  EXPECT_THROW(MissionTracker({}, {}), std::invalid_argument);
  EXPECT_THROW(MissionTracker({{std::numeric_limits<double>::quiet_NaN(), 0, 0}}, {}), std::invalid_argument);
  MissionOptions o;
  o.tolerance_m = 0;
  EXPECT_THROW(MissionTracker({{1, 0, 0}}, o), std::invalid_argument);
  LawnmowerOptions l;
  l.lane_spacing_m = 0;
  EXPECT_THROW(lawnmower(l), std::invalid_argument);
  OutAndBackOptions b;
  b.legs = 0;
  EXPECT_THROW(out_and_back(b), std::invalid_argument);
}

TEST(MissionTracker, NonFinitePositionsNeverReachAGoal) {
  MissionTracker t({{0, 0, 0}}, {});
  t.update(0, {0, 0, 0}, 0);
  EXPECT_EQ(t.update(1, Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()), 0).reached, 0u);
}

}  // namespace
}  // namespace canopy::mission
