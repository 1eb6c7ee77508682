#include "canopy/planner/reachability_flood.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "planner_test_maps.hpp"

namespace canopy::planner {
namespace {

using Eigen::Vector3d;

// The submap's frame K, turned 30° about z: its voxels are not aligned with the flood's
// lattice.
const Eigen::Isometry3d T_WK(Eigen::AngleAxisd(30 * M_PI / 180, Vector3d::UnitZ()));
// Midway between four pillars.
const Vector3d kStart = T_WK * Vector3d(1.0, 1.0, 1.5);

// Free space with thin pillars on a 2 m grid in K, and optionally a closed wall
// across x = 6 in W.
SubmapSpace pillar_field(bool wall) {
  SubmapSpace space(SubmapSpaceOptions{});
  space.set_submap(0, 0, 1, T_WK,
                   test::dense_box({-100, -100, 0}, {100, 100, 30}, 0.1, [&](const Vector3d& c_K) {
                     const Vector3d c_W = T_WK * c_K;
                     if (wall && std::abs(c_W.x() - 6) < 0.15) return true;
                     const double gx = std::remainder(c_K.x(), 2.0), gy = std::remainder(c_K.y(), 2.0);
                     return std::hypot(gx, gy) < 0.12;
                   }));
  return space;
}

// Every link of the flood is a valid segment, so any lattice path can be flown; with
// point checks alone some links cut through the corner of a pillar's margin.
TEST(ReachabilityFlood, EveryLinkIsAValidSegment) {
  const SubmapSpace space = pillar_field(false);
  const Vector3d& start = kStart;
  ASSERT_TRUE(space.point_valid(start));
  const ReachabilityFlood flood = flood_reachable(space, start, {0.3, 4.0, 1.0, 2.0});
  ASSERT_GT(flood.points.size(), 500u);
  ASSERT_EQ(flood.parent.size(), flood.points.size());
  for (std::size_t i = 1; i < flood.points.size(); ++i) {
    const Vector3d& from = flood.points[flood.parent[i]];
    EXPECT_TRUE(space.segment_valid(from, flood.points[i]))
        << from.transpose() << " -> " << flood.points[i].transpose();
    EXPECT_NEAR((flood.points[i] - from).norm(), 0.3, 1e-9);
    EXPECT_NEAR(flood.path_length_m[i], flood.path_length_m[flood.parent[i]] + 0.3, 1e-9);
  }
}

// Bounds and walls: nothing beyond the radius, outside the altitude band or behind a
// closed wall is reached; a lattice path runs from the start through neighbours.
TEST(ReachabilityFlood, StaysInItsBoundsAndInFrontOfAClosedWall) {
  const SubmapSpace space = pillar_field(true);
  const Vector3d& start = kStart;
  const ReachabilityFlood flood = flood_reachable(space, start, {0.3, 8.0, 1.0, 2.0});
  std::size_t farthest = 0;
  for (std::size_t i = 0; i < flood.points.size(); ++i) {
    const Vector3d& p = flood.points[i];
    EXPECT_LT(p.x(), 6 - 0.15 - 0.35);
    EXPECT_LE((p - start).cwiseAbs().maxCoeff(), 8.0 + 1e-9);
    EXPECT_GE(p.z(), 1.0 - 1e-9);
    EXPECT_LE(p.z(), 2.0 + 1e-9);
    if (flood.path_length_m[i] > flood.path_length_m[farthest]) farthest = i;
  }
  const auto path = flood.path_to(farthest);
  ASSERT_GE(path.size(), 2u);
  EXPECT_EQ(path.front(), start);
  EXPECT_EQ(path.back(), flood.points[farthest]);
  for (std::size_t k = 1; k < path.size(); ++k) EXPECT_NEAR((path[k] - path[k - 1]).norm(), 0.3, 1e-9);
}

}  // namespace
}  // namespace canopy::planner
