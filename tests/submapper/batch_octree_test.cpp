#include "batch_octree.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

namespace canopy::submapper {
namespace {

// OctoMap's own path for the same evidence: updateNode per voxel, inner nodes and pruning
// kept up to date (lazy_eval off).
void apply_per_voxel(octomap::OcTree& tree, const FrameEvidence& e) {
  const auto key = [](std::uint64_t code) {
    std::uint16_t x, y, z;
    morton_decode(code, x, y, z);
    return octomap::OcTreeKey(x, y, z);
  };
  for (const auto code : e.free) tree.updateNode(key(code), false, false);
  for (const auto code : e.occupied) tree.updateNode(key(code), true, false);
}

// Every node of `a` (leaves and inner) exists in `b` at the same depth with the same log-odds.
void expect_same_tree(const octomap::OcTree& a, const octomap::OcTree& b) {
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.getNumLeafNodes(), b.getNumLeafNodes());
  for (auto it = a.begin_tree(); it != a.end_tree(); ++it) {
    // search()'s depth 0 means the deepest level: the root is compared as the root.
    const octomap::OcTreeNode* other =
        it.getDepth() == 0 ? b.getRoot() : b.search(it.getKey(), it.getDepth());
    ASSERT_NE(other, nullptr) << "depth " << it.getDepth();
    EXPECT_FLOAT_EQ(other->getLogOdds(), it->getLogOdds()) << "depth " << it.getDepth();
    EXPECT_EQ(b.nodeHasChildren(other), a.nodeHasChildren(&*it));
  }
}

// Frames of random free and hit voxels in a 32³ block, and whole aligned 8³ blocks made
// free (pruned to one node) and then hit inside (expanded again): the batched pass
// builds the tree OctoMap's per-voxel updates build, node for node.
TEST(BatchOcTree, BuildsTheTreeOfOctoMapsPerVoxelUpdates) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> coordinate(32768 - 16, 32768 + 15);
  BatchOcTree batch(0.1);
  octomap::OcTree reference(0.1);
  for (int frame = 0; frame < 40; ++frame) {
    std::set<std::uint64_t> free, occupied;
    if (frame % 5 == 0) {  // a whole block, many times: clamped and pruned
      const int x0 = 32768 - 16 + 8 * (frame / 5 % 4);
      for (int x = x0; x < x0 + 8; ++x)
        for (int y = 32768; y < 32776; ++y)
          for (int z = 32768; z < 32776; ++z)
            free.insert(morton_code(static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y),
                                    static_cast<std::uint16_t>(z)));
    }
    for (int i = 0; i < 300; ++i) {
      const auto code = morton_code(static_cast<std::uint16_t>(coordinate(rng)),
                                    static_cast<std::uint16_t>(coordinate(rng)),
                                    static_cast<std::uint16_t>(coordinate(rng)));
      if (i % 4 == 0) {
        occupied.insert(code);
        free.erase(code);
      } else if (!occupied.contains(code)) {
        free.insert(code);
      }
    }
    const FrameEvidence e{{occupied.begin(), occupied.end()}, {free.begin(), free.end()}, 0};
    batch.apply(e);
    apply_per_voxel(reference, e);
    ASSERT_NO_FATAL_FAILURE(expect_same_tree(reference, batch)) << "after frame " << frame;
  }
  EXPECT_LT(batch.getNumLeafNodes(), 40u * 300u);  // the free blocks were pruned
}

TEST(BatchOcTree, NoEvidenceLeavesAnEmptyTreeEmpty) {
  BatchOcTree tree(0.1);
  tree.apply({});
  EXPECT_EQ(tree.size(), 0u);
  EXPECT_EQ(tree.getRoot(), nullptr);
}

}  // namespace
}  // namespace canopy::submapper
