#include "canopy/planner/submap_space.hpp"

#include <gtest/gtest.h>

#include <array>
#include <random>

#include "planner_test_maps.hpp"

namespace canopy::planner {
namespace {

using Eigen::Vector3d;

sim::Forest small_forest() {
  sim::ForestOptions o;
  o.size_m = 24;
  o.clear_radius_m = 1.5;
  o.seed = 7;
  return sim::generate_forest(o);
}

constexpr std::array kRules{ConflictRule::newest, ConflictRule::vote, ConflictRule::any};

// Observed free space with one trunk of radius 0.3 m at `trunk`.
FreeSpaceGrid::DenseVoxels trunk_at(const Eigen::Vector2d& trunk) {
  return test::dense_box({-20, -30, 0}, {120, 30, 30}, 0.1,
                         [trunk](const Vector3d& c) { return (c.head<2>() - trunk).norm() < 0.3; });
}

// Two submaps of one place that drift left apart: each sees the trunk where its frame
// put it.
SubmapSpace older_and_newer_trunk(ConflictRule rule, const Eigen::Vector2d& older,
                                  const Eigen::Vector2d& newer) {
  SubmapSpaceOptions options;
  options.conflict_rule = rule;
  SubmapSpace space(options);
  space.set_submap(0, 0, 1, Eigen::Isometry3d::Identity(), trunk_at(older));
  space.set_submap(1, 30, 1, Eigen::Isometry3d::Identity(), trunk_at(newer));
  return space;
}

// The paper's check against the true geometry: over 10,000 random segments in a
// forest mapped with ground-truth depth (three submaps, each in its own frame), no
// segment reported valid comes closer to a trunk than its radius plus the robot's, or
// to the ground than the robot's radius; and the check is not trivially "no".
TEST(SubmapSpace, NoValidSegmentTouchesAnInflatedTrunk) {
  const sim::Forest forest = small_forest();
  ASSERT_GT(forest.trees.size(), 10u);
  SubmapSpaceOptions options;
  SubmapSpace space(options);
  test::map_forest(forest, 3, space);
  ASSERT_EQ(space.selected().size(), 3u);

  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> xy(-9, 9), z(0.2, 3.5), length(0.2, 6);
  int valid = 0, touching = 0;
  const int segments = 10000;
  for (int i = 0; i < segments; ++i) {
    const Vector3d a(xy(rng), xy(rng), z(rng));
    const Vector3d direction = Vector3d(xy(rng), xy(rng), 0.3 * xy(rng)).normalized();
    const Vector3d b = a + length(rng) * direction;
    if (!space.segment_valid(a, b)) continue;
    ++valid;
    double clearance = std::min(a.z(), b.z());
    for (const auto& t : forest.trees)
      clearance = std::min(clearance, test::distance_to_axis(a, b, t.x, t.y) - t.radius);
    if (clearance < options.robot_radius_m) {
      ++touching;
      ADD_FAILURE() << "valid segment " << a.transpose() << " → " << b.transpose() << " has clearance "
                    << clearance;
    }
  }
  EXPECT_EQ(touching, 0);
  EXPECT_GT(valid, segments / 20) << "almost nothing valid: the test would prove nothing";
  RecordProperty("valid_segments", valid);
}

// A segment free across two submaps (neither holds all of it) is valid: the union is
// per sample.
TEST(SubmapSpace, SegmentsMayStraddleSubmaps) {
  auto free_box = [](int x0, int x1) {
    return test::dense_box({x0, -20, 0}, {x1, 20, 40}, 0.1, [](const Vector3d&) { return false; });
  };
  SubmapSpace space({});
  space.set_submap(0, 0, 1, Eigen::Isometry3d::Identity(), free_box(-50, 10));
  space.set_submap(1, 10, 1, Eigen::Isometry3d::Identity(), free_box(0, 60));
  const Vector3d a(-3, 0, 2), b(4, 0, 2);
  EXPECT_TRUE(space.segment_valid(a, b));
  space.select({0});
  EXPECT_FALSE(space.segment_valid(a, b));
  space.select({1});
  EXPECT_FALSE(space.segment_valid(a, b));
}

// Two submaps of one place, 0.8 m apart by drift: each sees the trunk where its frame
// put it, and the newer one agrees with the vehicle's current estimate (drift grows
// with distance travelled). Per sample, each point of the line through the newer
// submap's trunk is free in the older one — the union opens a way through the trunk.
// The newest observation and the vote both believe the trunk.
TEST(SubmapSpace, ADriftedOlderSubmapOpensNoWayThroughATrunk) {
  const Vector3d a(0, 0, 1.5), b(10, 0, 1.5);
  for (const ConflictRule rule : kRules) {
    SubmapSpace space = older_and_newer_trunk(rule, {5, 0.8}, {5, 0});
    EXPECT_EQ(space.segment_valid(a, b), rule == ConflictRule::any) << name_of(rule);
    space.select({0});
    EXPECT_FALSE(space.segment_valid({0, 0.8, 1.5}, {10, 0.8, 1.5})) << name_of(rule);
  }
}

// The same two submaps seen from the other side: the older one's trunk sits where the
// newer one saw free space. The vote believes the stale trunk and blocks the way (and,
// next to it, the vehicle's own position); the newest observation does not, and of the
// three only the union flies through the trunk the newer submap sees.
TEST(SubmapSpace, ADriftedOlderSubmapBlocksNothingTheNewestSawFree) {
  const Vector3d a(0, 0, 1.5), b(10, 0, 1.5), vehicle(5, -0.2, 1.5);
  for (const ConflictRule rule : kRules) {
    SubmapSpace space = older_and_newer_trunk(rule, {5, 0}, {5, 0.8});
    space.set_vehicle(vehicle);
    EXPECT_EQ(space.segment_valid(a, b), rule != ConflictRule::vote) << name_of(rule);
    EXPECT_EQ(space.point_valid(vehicle), rule != ConflictRule::vote) << name_of(rule);
    EXPECT_EQ(space.segment_valid({0, 0.8, 1.5}, {10, 0.8, 1.5}), rule == ConflictRule::any) << name_of(rule);
  }
}

// Where the newest submap has not looked, the next older one that did decides.
TEST(SubmapSpace, OlderSubmapsSpeakWhereNoNewerOneLooked) {
  auto box = [](int x0, int x1, bool with_trunk) {
    return test::dense_box({x0, -30, 0}, {x1, 30, 30}, 0.1, [with_trunk](const Vector3d& c) {
      return with_trunk && (c.head<2>() - Eigen::Vector2d(2, 0)).norm() < 0.3;
    });
  };
  SubmapSpace space({});
  space.set_submap(0, 0, 1, Eigen::Isometry3d::Identity(), box(-20, 120, true));
  space.set_submap(1, 30, 1, Eigen::Isometry3d::Identity(), box(50, 120, false));  // from x = 5 on
  EXPECT_FALSE(space.point_valid({2, 0, 1.5})) << "only the older submap looked there";
  EXPECT_TRUE(space.point_valid({2, 1, 1.5}));
  EXPECT_TRUE(space.point_valid({8, 0, 1.5}));
}

// A spurious obstacle in one submap (stereo noise, kept since that submap froze) is
// outvoted by the two that saw the place free later (vote), and overruled by the first
// that saw it free later (newest).
TEST(SubmapSpace, ASpuriousObstacleInAnOlderSubmapIsOverruled) {
  auto box = [](bool with_speck) {
    return test::dense_box({-20, -30, 0}, {120, 30, 30}, 0.1, [with_speck](const Vector3d& c) {
      return with_speck && (c - Vector3d(5, 0, 1.5)).norm() < 0.1;
    });
  };
  for (const ConflictRule rule : {ConflictRule::newest, ConflictRule::vote}) {
    SubmapSpaceOptions options;
    options.conflict_rule = rule;
    SubmapSpace space(options);
    space.set_submap(0, 0, 1, Eigen::Isometry3d::Identity(), box(true));
    space.set_submap(1, 20, 1, Eigen::Isometry3d::Identity(), box(false));
    EXPECT_EQ(space.point_valid({5, 0, 1.5}), rule == ConflictRule::newest) << "one against one";
    space.set_submap(2, 40, 1, Eigen::Isometry3d::Identity(), box(false));
    EXPECT_TRUE(space.point_valid({5, 0, 1.5})) << name_of(rule);
  }
}

// The vehicle next to what a drifted older submap saw as a trunk, where the newest
// submap has not looked (the camera looks ahead): its own position is blocked, and the
// nearest valid point it can move to without touching what the newest submap saw
// occupied is where the plan starts.
TEST(SubmapSpace, EscapesABlockedStartToTheNearestValidPoint) {
  SubmapSpace space({});
  space.set_submap(0, 0, 1, Eigen::Isometry3d::Identity(),
                   test::dense_box({-20, -30, 0}, {120, 30, 30}, 0.1, [](const Vector3d& c) {
                     return (c.head<2>() - Eigen::Vector2d(5, 0.5)).norm() < 0.3;  // older, drifted
                   }));
  space.set_submap(1, 30, 1, Eigen::Isometry3d::Identity(),
                   test::dense_box({56, -30, 0}, {120, 30, 30}, 0.1, [](const Vector3d& c) {
                     return (c.head<2>() - Eigen::Vector2d(7, -0.5)).norm() < 0.3;  // newest, ahead
                   }));
  const Vector3d vehicle(5, -0.1, 1.5);
  space.set_vehicle(vehicle);
  ASSERT_FALSE(space.point_valid(vehicle));
  const auto escape = space.escape_point(vehicle, 1.0);
  ASSERT_TRUE(escape.has_value());
  EXPECT_TRUE(space.point_valid(*escape));
  EXPECT_LT((*escape - vehicle).norm(), 0.5);
  EXPECT_LT(escape->y(), vehicle.y()) << "away from the obstacle";
  EXPECT_FALSE(space.escape_point(vehicle, 0.05).has_value()) << "nothing valid that close";
}

// Tracking error brought the vehicle closer to a trunk than the planner's margin, in
// the newest submap itself: the move out starts inside the margin and leaves it.
TEST(SubmapSpace, EscapesFromInsideTheNewestSubmapsMarginAwayFromTheTrunk) {
  const Eigen::Vector2d trunk(5, 0);
  SubmapSpace space({});
  space.set_submap(0, 0, 1, Eigen::Isometry3d::Identity(), trunk_at(trunk));
  const Vector3d vehicle(4.34, 0.05, 1.5);  // 0.36 m from the trunk's surface
  space.set_vehicle(vehicle);
  ASSERT_FALSE(space.point_valid(vehicle));
  const auto escape = space.escape_point(vehicle, 1.0);
  ASSERT_TRUE(escape.has_value());
  EXPECT_TRUE(space.point_valid(*escape));
  EXPECT_GT((escape->head<2>() - trunk).norm(), (vehicle.head<2>() - trunk).norm());
}

// Between two walls, each within the margin of the vehicle: the nearest valid points
// lie beyond a wall, and no move passes through one.
TEST(SubmapSpace, NeverEscapesThroughAnObstacle) {
  SubmapSpace space({});
  space.set_submap(0, 0, 1, Eigen::Isometry3d::Identity(),
                   test::dense_box({20, -30, 0}, {80, 30, 30}, 0.1, [](const Vector3d& c) {
                     return (c.x() > 4.0 && c.x() < 4.2) || (c.x() > 5.0 && c.x() < 5.3);
                   }));
  const Vector3d vehicle(4.6, 0, 1.5);
  space.set_vehicle(vehicle);
  ASSERT_FALSE(space.point_valid(vehicle));
  ASSERT_TRUE(space.point_valid({6.0, 0, 1.5}));
  EXPECT_FALSE(space.escape_point(vehicle, 1.5).has_value());
}

// Submaps are checked in their own frame: moving a submap's pose moves its free space.
TEST(SubmapSpace, FollowsSubmapPoses) {
  SubmapSpace space({});
  space.set_submap(4, 40, 1, Eigen::Isometry3d::Identity(),
                   test::dense_box({-20, -20, 0}, {20, 20, 40}, 0.1, [](const Vector3d&) { return false; }));
  EXPECT_TRUE(space.point_valid({0, 0, 2}));
  EXPECT_FALSE(space.point_valid({10, 0, 2}));
  Eigen::Isometry3d moved = Eigen::Isometry3d::Identity();
  moved.translation() = Vector3d(10, 0, 0);
  space.set_pose(4, moved);
  EXPECT_FALSE(space.point_valid({0, 0, 2}));
  EXPECT_TRUE(space.point_valid({10, 0, 2}));
  const auto box = space.bounds();
  ASSERT_TRUE(box.has_value());
  EXPECT_LT(box->min.x(), 8.1);
  EXPECT_GT(box->max.x(), 11.9);
  EXPECT_TRUE(space.has(4, 1));
  EXPECT_FALSE(space.has(4, 2));
}

// Around the vehicle unknown space is accepted, observed occupied space is not.
TEST(SubmapSpace, VehicleZoneAvoidsOnlyObservedObstacles) {
  SubmapSpace space({});
  space.set_submap(0, 0, 1, Eigen::Isometry3d::Identity(),
                   test::dense_box({0, -20, 0}, {40, 20, 40}, 0.1, [](const Vector3d& c) {
                     return (c.head<2>() - Eigen::Vector2d(0.5, 0.8)).norm() < 0.1;  // a thin pole
                   }));
  const Vector3d behind(-0.5, 0, 2);  // unknown: behind the camera
  EXPECT_FALSE(space.point_valid(behind));
  space.set_vehicle({-0.3, 0, 2});
  EXPECT_TRUE(space.point_valid(behind));
  EXPECT_FALSE(space.point_valid({0.3, 0.7, 2}));  // next to the pole, inside the zone
  EXPECT_FALSE(space.point_valid({-3, 0, 2}));     // unknown outside the zone
}

TEST(ConflictRule, NamesRoundTrip) {
  for (const ConflictRule rule : kRules) EXPECT_EQ(enum_from_name<ConflictRule>(name_of(rule)), rule);
  EXPECT_FALSE(enum_from_name<ConflictRule>("union").has_value());
}

TEST(SubmapSpaceOptions, Validation) {
  std::string error;
  EXPECT_TRUE(SubmapSpaceOptions{}.IsValid(&error)) << error;
  SubmapSpaceOptions o;
  o.robot_radius_m = 0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("robot_radius_m"), std::string::npos);
  EXPECT_THROW(SubmapSpace{o}, std::invalid_argument);
}

}  // namespace
}  // namespace canopy::planner
