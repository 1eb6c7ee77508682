// The leaves of an OctoMap tree read straight from its binary stream (octomap_msgs'
// binary data, OccupancyOcTreeBase::writeBinaryData), without building the tree: the
// planner needs only which voxels are free or occupied, and the tree's nodes cost more
// to allocate than the grid costs to fill.
//
// The stream, depth first from the root: two bytes per inner node, two bits per child in
// OctoMap's child order (x + 2y + 4z; bit 2i of the first byte for children 0–3, of the
// second for 4–7), read as the value (bit 2i+1, bit 2i): 0 unknown, 1 free leaf,
// 2 occupied leaf, 3 inner node, whose own bytes follow its parent's, in child order.
#pragma once

#include <array>
#include <string_view>
#include <vector>

namespace canopy::planner {

struct OctomapLeaf {
  std::array<int, 3> cell{0, 0, 0};  // the leaf's lowest voxel, as a cell index (OctoMap key − 32768)
  int extent = 1;                    // voxels per edge: a pruned leaf is a cube of 2^k voxels
  bool occupied = false;
};

// Throws std::invalid_argument, naming the byte offset, when the stream ends inside a
// node, nests below single voxels (OctoMap's depth 16) or goes on after the tree.
// An empty stream is the empty tree.
std::vector<OctomapLeaf> octomap_leaves(std::string_view binary);

}  // namespace canopy::planner
