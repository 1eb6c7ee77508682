#include "canopy/planner/path_planner.hpp"

#include <gtest/gtest.h>

#include "planner_test_maps.hpp"

namespace canopy::planner {
namespace {

using Eigen::Vector3d;

// 20 m × 10 m × 3 m of observed free space with a wall at x = 10 that has one gap
// (y in [6, 8]); `closed` removes the gap.
SubmapSpace walled_space(bool closed) {
  SubmapSpace space({});
  space.set_submap(0, 0, 1, Eigen::Isometry3d::Identity(),
                   test::dense_box({0, 0, 0}, {200, 100, 30}, 0.1, [closed](const Vector3d& c) {
                     const bool wall = std::abs(c.x() - 10) < 0.15;
                     return wall && (closed || c.y() < 6 || c.y() > 8);
                   }));
  return space;
}

PathPlannerOptions fast(const std::string& planner) {
  seed_planning(1);  // OMPL's sampling, seeded as the component does: the same plans every run
  PathPlannerOptions o;
  o.planner = planner;
  o.time_limit_s = 0.3;
  o.altitude_min_m = 0.5;
  o.altitude_max_m = 2.5;
  return o;
}

class PlannerByName : public ::testing::TestWithParam<std::string> {};

TEST_P(PlannerByName, FindsTheGapInTheWall) {
  const SubmapSpace space = walled_space(false);
  const Vector3d start(2, 2, 1.5), goal(18, 2, 1.5);
  const PathResult result = plan_path(space, start, goal, fast(GetParam()));
  ASSERT_TRUE(result.ok()) << name_of(result.outcome);
  EXPECT_EQ(result.path.front(), start);
  EXPECT_EQ(result.path.back(), goal);
  bool through_gap = false;
  for (std::size_t i = 1; i < result.path.size(); ++i) {
    EXPECT_TRUE(space.segment_valid(result.path[i - 1], result.path[i]));
    const Vector3d& a = result.path[i - 1];
    const Vector3d& b = result.path[i];
    if ((a.x() - 10) * (b.x() - 10) <= 0) {
      const double f = (10 - a.x()) / (b.x() - a.x());
      const double y = a.y() + f * (b.y() - a.y());
      through_gap = through_gap || (y > 6 && y < 8);
    }
  }
  EXPECT_TRUE(through_gap);
  EXPECT_GT(result.length_m, (goal - start).norm());
  EXPECT_LE(result.first_solution_ms, result.total_ms);
}

INSTANTIATE_TEST_SUITE_P(Planners, PlannerByName,
                         ::testing::Values("InformedRRTstar", "RRTConnect", "BITstar"));

// A free straight line: with a 2 s budget, the planner stops at the first path within
// 5 % of it instead of optimising to the limit.
TEST(PlanPath, StopsAtANearStraightPath) {
  const SubmapSpace space = walled_space(false);
  const Vector3d start(2, 2, 1.5), goal(8, 5, 1.5);
  PathPlannerOptions o = fast("InformedRRTstar");
  o.time_limit_s = 2;
  o.near_straight_fraction = 0.05;
  const PathResult result = plan_path(space, start, goal, o);
  ASSERT_TRUE(result.ok()) << name_of(result.outcome);
  EXPECT_LT(result.total_ms, 1000);
  EXPECT_LE(result.length_m, 1.05 * (goal - start).norm());
  o.near_straight_fraction = -0.1;
  EXPECT_THROW(plan_path(space, start, goal, o), std::invalid_argument);
}

TEST(PlanPath, ClosedWallHasNoSolution) {
  const SubmapSpace space = walled_space(true);
  const PathResult result = plan_path(space, {2, 2, 1.5}, {18, 2, 1.5}, fast("RRTConnect"));
  EXPECT_EQ(result.outcome, PlanOutcome::no_solution);
  EXPECT_TRUE(result.path.empty());
}

TEST(PlanPath, ReportsInvalidEndsAndEmptyMaps) {
  const SubmapSpace space = walled_space(false);
  EXPECT_EQ(plan_path(space, {2, 2, 1.5}, {10, 2, 1.5}, fast("RRTConnect")).outcome,
            PlanOutcome::invalid_goal);
  EXPECT_EQ(plan_path(space, {-5, 2, 1.5}, {18, 2, 1.5}, fast("RRTConnect")).outcome,
            PlanOutcome::invalid_start);
  const SubmapSpace empty({});
  EXPECT_EQ(plan_path(empty, {0, 0, 1}, {1, 0, 1}, fast("RRTConnect")).outcome, PlanOutcome::empty_map);
}

// A chain of 0.5 m steps through the wall's gap is shortened to a few straight pieces,
// each valid; a chain that crosses the wall is refused.
TEST(ShortenedPath, StraightensAValidChainAndRefusesAnInvalidOne) {
  const SubmapSpace space = walled_space(false);
  std::vector<Vector3d> chain;
  auto walk = [&chain](Vector3d from, const Vector3d& to) {
    const int steps = static_cast<int>(std::ceil((to - from).norm() / 0.5));
    for (int i = chain.empty() ? 0 : 1; i <= steps; ++i)
      chain.push_back(from + (to - from) * (1.0 * i / steps));
  };
  walk({2, 2, 1.5}, {2, 7, 1.5});
  walk({2, 7, 1.5}, {18, 7, 1.5});
  walk({18, 7, 1.5}, {18, 2, 1.5});
  const PathResult result = shortened_path(space, chain);
  ASSERT_TRUE(result.ok());
  EXPECT_EQ(result.path.front(), chain.front());
  EXPECT_EQ(result.path.back(), chain.back());
  EXPECT_LE(result.path.size(), 5u);
  EXPECT_LT(result.length_m, path_length(chain));
  for (std::size_t i = 1; i < result.path.size(); ++i)
    EXPECT_TRUE(space.segment_valid(result.path[i - 1], result.path[i]));

  const std::vector<Vector3d> through_the_wall{{8, 2, 1.5}, {9.5, 2, 1.5}, {10.5, 2, 1.5}, {12, 2, 1.5}};
  EXPECT_FALSE(shortened_path(space, through_the_wall).ok());
  EXPECT_FALSE(shortened_path(space, {{2, 2, 1.5}}).ok()) << "one point is no path";
}

TEST(PathPlannerOptions, UnknownPlannerNamesTheAvailableOnes) {
  PathPlannerOptions o;
  o.planner = "RRTfast";
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("RRTfast"), std::string::npos);
  EXPECT_NE(error.find("InformedRRTstar"), std::string::npos);
  EXPECT_NE(error.find("BITstar"), std::string::npos);
  EXPECT_THROW(plan_path(walled_space(false), {2, 2, 1.5}, {18, 2, 1.5}, o), std::invalid_argument);
}

}  // namespace
}  // namespace canopy::planner
