#include "octomap_leaves.hpp"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <random>
#include <sstream>
#include <tuple>

namespace canopy::planner {
namespace {

using LeafTuple = std::tuple<int, int, int, int, bool>;

std::string binary_of(const octomap::OcTree& tree) {
  std::ostringstream out;
  tree.writeBinaryData(out);
  return out.str();
}

// The leaves OctoMap itself reads back from the stream.
std::vector<LeafTuple> leaves_by_octomap(const std::string& binary, double resolution) {
  octomap::OcTree tree(resolution);
  std::istringstream in(binary);
  tree.readBinaryData(in);
  std::vector<LeafTuple> leaves;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    const octomap::OcTreeKey k = it.getIndexKey();
    leaves.emplace_back(k[0] - 32768, k[1] - 32768, k[2] - 32768, 1 << (16 - it.getDepth()),
                        tree.isNodeOccupied(*it));
  }
  std::sort(leaves.begin(), leaves.end());
  return leaves;
}

std::vector<LeafTuple> leaves_read(const std::string& binary) {
  std::vector<LeafTuple> leaves;
  for (const OctomapLeaf& l : octomap_leaves(binary))
    leaves.emplace_back(l.cell[0], l.cell[1], l.cell[2], l.extent, l.occupied);
  std::sort(leaves.begin(), leaves.end());
  return leaves;
}

// Free blocks (which OctoMap prunes to large leaves) with occupied voxels scattered in
// and around them, on both sides of the key origin.
TEST(OctomapLeaves, ReadsTheLeavesOctoMapReads) {
  octomap::OcTree tree(0.1);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> coordinate(-3.0, 3.0);
  for (double x = -1.55; x < 1.6; x += 0.1)  // voxel centres
    for (double y = -1.55; y < 1.6; y += 0.1)
      for (double z = 0.05; z < 1.6; z += 0.1) tree.updateNode(octomap::point3d(x, y, z), false);
  for (int k = 0; k < 300; ++k)
    tree.updateNode(octomap::point3d(coordinate(rng), coordinate(rng), coordinate(rng)), true);
  tree.updateNode(octomap::point3d(250.0, -170.0, 3.0), true);  // far from the rest
  tree.prune();
  const std::string binary = binary_of(tree);
  const auto expected = leaves_by_octomap(binary, 0.1);
  ASSERT_GT(expected.size(), 300u);
  EXPECT_TRUE(std::any_of(expected.begin(), expected.end(), [](const LeafTuple& l) {
    return std::get<3>(l) >= 8;
  })) << "the test needs pruned leaves";
  EXPECT_EQ(leaves_read(binary), expected);
}

TEST(OctomapLeaves, TheEmptyStreamIsTheEmptyTree) { EXPECT_TRUE(octomap_leaves("").empty()); }

TEST(OctomapLeaves, RefusesMalformedStreamsNamingTheByte) {
  octomap::OcTree tree(0.1);
  tree.updateNode(octomap::point3d(0.05, 0.05, 0.05), true);
  const std::string binary = binary_of(tree);
  ASSERT_EQ(binary.size(), 32u);  // 16 inner nodes of two bytes down to the voxel
  auto message_of = [](const std::string& data) {
    try {
      octomap_leaves(data);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message_of(binary.substr(0, 31)).find("ends inside a node at byte 30 of 31"), std::string::npos);
  EXPECT_NE(message_of(binary + "xy").find("2 bytes follow the tree"), std::string::npos);
  // Every node claiming eight inner children: nests deeper than voxels.
  EXPECT_NE(message_of(std::string(40, '\xff')).find("single-voxel child"), std::string::npos);
}

}  // namespace
}  // namespace canopy::planner
