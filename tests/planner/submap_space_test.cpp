#include "canopy/planner/submap_space.hpp"

#include <gtest/gtest.h>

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
// put it. Per sample, each point of the line through the true trunk (at y = 0) is free in
// the misaligned submap — the union would open a way through the trunk. One submap
// against one, the obstacle is believed.
TEST(SubmapSpace, ATrunkIsBelievedUnlessMoreSubmapsSawThePlaceFree) {
  auto trunk_at = [](const Eigen::Vector2d& trunk) {
    return test::dense_box({-20, -30, 0}, {120, 30, 30}, 0.1,
                           [trunk](const Vector3d& c) { return (c.head<2>() - trunk).norm() < 0.3; });
  };
  const Vector3d a(0, 0, 1.5), b(10, 0, 1.5);
  for (const bool blocks : {true, false}) {
    SubmapSpaceOptions options;
    options.obstacles_vote = blocks;
    SubmapSpace space(options);
    space.set_submap(0, 0, 1, Eigen::Isometry3d::Identity(), trunk_at({5, 0}));     // aligned
    space.set_submap(1, 30, 1, Eigen::Isometry3d::Identity(), trunk_at({5, 0.8}));  // drifted
    EXPECT_EQ(space.segment_valid(a, b), !blocks) << "obstacles_vote " << blocks;
    space.select({1});
    EXPECT_FALSE(space.segment_valid({0, 0.8, 1.5}, {10, 0.8, 1.5}));
  }
}

// A spurious obstacle in one submap (stereo noise, kept since that submap froze) is
// outvoted by the two that saw the place free later (with obstacles_vote).
TEST(SubmapSpace, ASpuriousObstacleInOneSubmapIsOutvoted) {
  auto box = [](bool with_speck) {
    return test::dense_box({-20, -30, 0}, {120, 30, 30}, 0.1, [with_speck](const Vector3d& c) {
      return with_speck && (c - Vector3d(5, 0, 1.5)).norm() < 0.1;
    });
  };
  SubmapSpaceOptions options;
  options.obstacles_vote = true;
  SubmapSpace space(options);
  space.set_submap(0, 0, 1, Eigen::Isometry3d::Identity(), box(true));
  space.set_submap(1, 20, 1, Eigen::Isometry3d::Identity(), box(false));
  EXPECT_FALSE(space.point_valid({5, 0, 1.5})) << "one against one";
  space.set_submap(2, 40, 1, Eigen::Isometry3d::Identity(), box(false));
  EXPECT_TRUE(space.point_valid({5, 0, 1.5}));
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
