#include "canopy/planner/free_space_grid.hpp"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <limits>
#include <random>
#include <sstream>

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

// The dense voxels of an OctoMap tree, from OctoMap's own leaf iterator.
FreeSpaceGrid::DenseVoxels dense_of(const octomap::OcTree& tree, const Eigen::Vector3i& lo,
                                    const Eigen::Vector3i& hi) {
  FreeSpaceGrid::DenseVoxels d =
      test::dense_box(lo, hi, tree.getResolution(), [](const Vector3d&) { return false; });
  std::fill(d.voxels.begin(), d.voxels.end(), FreeSpaceGrid::Voxel::unknown);
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    const octomap::OcTreeKey k = it.getIndexKey();
    const int extent = 1 << (16 - it.getDepth());
    for (int z = 0; z < extent; ++z)
      for (int y = 0; y < extent; ++y)
        for (int x = 0; x < extent; ++x) {
          const Eigen::Vector3i c(k[0] - 32768 + x - lo.x(), k[1] - 32768 + y - lo.y(),
                                  k[2] - 32768 + z - lo.z());
          if ((c.array() < 0).any() || (c.array() >= (hi - lo).array()).any()) continue;
          d.voxels[(static_cast<std::size_t>(c.z()) * d.size[1] + c.y()) * d.size[0] + c.x()] =
              tree.isNodeOccupied(*it) ? FreeSpaceGrid::Voxel::occupied : FreeSpaceGrid::Voxel::free;
        }
  }
  return d;
}

// A free box pruned into large leaves, with occupied voxels in it: the grid read from
// the stream is the grid of the same voxels given densely, voxel for voxel.
TEST(FreeSpaceGrid, TheOctomapStreamGivesTheGridOfItsVoxels) {
  octomap::OcTree tree(0.1);
  for (double x = -1.55; x < 1.6; x += 0.1)
    for (double y = -1.55; y < 1.6; y += 0.1)
      for (double z = 0.05; z < 1.6; z += 0.1) tree.updateNode(octomap::point3d(x, y, z), false);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> xy(-1.6, 1.6), height(0.0, 1.6);
  for (int k = 0; k < 10; ++k) tree.updateNode(octomap::point3d(xy(rng), xy(rng), height(rng)), true);
  tree.prune();
  std::ostringstream binary;
  tree.writeBinaryData(binary);
  const FreeSpaceGrid streamed = FreeSpaceGrid::from_octomap_binary(binary.str(), 0.1, 0.25);
  const FreeSpaceGrid dense = FreeSpaceGrid::from_voxels(dense_of(tree, {-16, -16, 0}, {16, 16, 16}), 0.25);
  ASSERT_GT(dense.safe_voxels(), 1000u);
  EXPECT_EQ(streamed.safe_voxels(), dense.safe_voxels());
  EXPECT_EQ(streamed.box_min(), dense.box_min());
  EXPECT_EQ(streamed.box_max(), dense.box_max());
  int differ = 0;
  for (double x = -2.05; x < 2.1; x += 0.1)
    for (double y = -2.05; y < 2.1; y += 0.1)
      for (double z = -0.45; z < 2.1; z += 0.1) {
        const Vector3d p(x, y, z);
        differ += streamed.safe(p) != dense.safe(p) || streamed.unobstructed(p) != dense.unobstructed(p);
      }
  EXPECT_EQ(differ, 0);
}

TEST(FreeSpaceGrid, RefusesAStreamThatDoesNotParse) {
  EXPECT_THROW(FreeSpaceGrid::from_octomap_binary(std::string(40, '\xff'), 0.1, 0.3), std::invalid_argument);
  EXPECT_THROW(FreeSpaceGrid::from_octomap_binary("\x01", 0.1, 0.3), std::invalid_argument);
  // Well-formed, but one free leaf of half the key space per axis: refused before allocating.
  try {
    FreeSpaceGrid::from_octomap_binary(std::string("\x01\x00", 2), 0.1, 0.3);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("32768 x 32768 x 32768 voxels"), std::string::npos) << e.what();
  }
}

TEST(FreeSpaceGrid, EmptyOctreeHasNoSafeSpace) {
  const FreeSpaceGrid grid = FreeSpaceGrid::from_octomap_binary("", 0.1, 0.3);
  EXPECT_EQ(grid.safe_voxels(), 0u);
  EXPECT_FALSE(grid.safe({0, 0, 0}));
}

}  // namespace
}  // namespace canopy::planner
