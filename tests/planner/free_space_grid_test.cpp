#include "canopy/planner/free_space_grid.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "planner_test_maps.hpp"

namespace canopy::planner {
namespace {

using Eigen::Vector3d;

// A 3 m cube of free voxels (cells 0..29) in unknown space, clearance 0.25 m: a voxel
// is safe when a ball anywhere in it stays inside the cube — cells 3..26 on each axis.
TEST(FreeSpaceGrid, SafeExactlyWhereTheBallStaysInObservedFreeSpace) {
  const auto dense = test::dense_box({0, 0, 0}, {30, 30, 30}, 0.1, [](const Vector3d&) { return false; });
  const FreeSpaceGrid grid = FreeSpaceGrid::from_voxels(dense, 0.25);
  EXPECT_TRUE(grid.safe({1.5, 1.5, 1.5}));
  EXPECT_TRUE(grid.safe({0.35, 1.5, 1.5}));
  EXPECT_FALSE(grid.safe({0.25, 1.5, 1.5}));
  EXPECT_TRUE(grid.safe({2.65, 1.5, 1.5}));
  EXPECT_FALSE(grid.safe({2.75, 1.5, 1.5}));
  EXPECT_FALSE(grid.safe({1.5, 1.5, 2.75}));
  EXPECT_FALSE(grid.safe({-5, 1.5, 1.5}));  // outside: unknown
  EXPECT_EQ(grid.safe_voxels(), 24u * 24u * 24u);
  EXPECT_FALSE(grid.safe({std::numeric_limits<double>::quiet_NaN(), 1.5, 1.5}));
}

TEST(FreeSpaceGrid, OccupiedVoxelsBlockABallAroundThem) {
  const auto dense = test::dense_box({0, 0, 0}, {40, 40, 40}, 0.1, [](const Vector3d& c) {
    return (c - Vector3d(2.05, 2.05, 2.05)).norm() < 0.01;  // one voxel, cell 20
  });
  const FreeSpaceGrid grid = FreeSpaceGrid::from_voxels(dense, 0.3);
  EXPECT_FALSE(grid.safe({2.05, 2.05, 2.05}));
  EXPECT_FALSE(grid.safe({2.05 + 0.3, 2.05, 2.05}));  // the ball reaches the voxel
  EXPECT_TRUE(grid.safe({2.05 + 0.5, 2.05, 2.05}));   // more than r + one voxel away
  EXPECT_FALSE(grid.unobstructed({2.05 + 0.3, 2.05, 2.05}));
  EXPECT_TRUE(grid.unobstructed({2.05 + 0.5, 2.05, 2.05}));
  // Unknown space blocks `safe` but not `unobstructed`.
  EXPECT_FALSE(grid.safe({0.15, 2.0, 2.0}));
  EXPECT_TRUE(grid.unobstructed({0.15, 2.0, 2.0}));
  EXPECT_TRUE(grid.unobstructed({-20, 0, 0}));
  EXPECT_FALSE(grid.unobstructed({std::numeric_limits<double>::quiet_NaN(), 0, 0}));
}

TEST(FreeSpaceGrid, RejectsInconsistentInput) {
  FreeSpaceGrid::DenseVoxels dense;
  dense.size = {2, 2, 2};
  dense.voxels.resize(3);
  EXPECT_THROW(FreeSpaceGrid::from_voxels(dense, 0.2), std::invalid_argument);
  dense.voxels.resize(8);
  EXPECT_THROW(FreeSpaceGrid::from_voxels(dense, -1), std::invalid_argument);
}

TEST(FreeSpaceGrid, EmptyOctreeHasNoSafeSpace) {
  const FreeSpaceGrid grid = FreeSpaceGrid::from_octomap_binary("", 0.1, 0.3);
  EXPECT_EQ(grid.safe_voxels(), 0u);
  EXPECT_FALSE(grid.safe({0, 0, 0}));
}

}  // namespace
}  // namespace canopy::planner
