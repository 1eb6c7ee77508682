#include "octomap_leaves.hpp"

#include <cstdint>
#include <stdexcept>
#include <string>

namespace canopy::planner {

namespace {

constexpr int kTreeDepth = 16;  // OctoMap's OcTree: 16-bit keys
constexpr int kKeyOfCellZero = 32768;

class StreamReader {
 public:
  StreamReader(std::string_view binary, std::vector<OctomapLeaf>& leaves)
      : binary_(binary), leaves_(leaves) {}

  void read_tree() {
    read_node({0, 0, 0}, 0);
    if (position_ != binary_.size())
      throw std::invalid_argument("OctoMap binary data: " + std::to_string(binary_.size() - position_) +
                                  " bytes follow the tree, which ends at byte " + std::to_string(position_));
  }

 private:
  // The node at `depth` whose lowest key is `corner`.
  void read_node(const std::array<int, 3>& corner, int depth) {
    if (binary_.size() - position_ < 2)
      throw std::invalid_argument("OctoMap binary data ends inside a node at byte " +
                                  std::to_string(position_) + " of " + std::to_string(binary_.size()));
    const unsigned children =
        static_cast<unsigned char>(binary_[position_]) |
        (static_cast<unsigned>(static_cast<unsigned char>(binary_[position_ + 1])) << 8);
    const std::size_t node_position = position_;
    position_ += 2;
    const int child_extent = 1 << (kTreeDepth - depth - 1);
    std::array<std::array<int, 3>, 8> inner_corners{};
    int inner = 0;
    for (int i = 0; i < 8; ++i) {
      const unsigned code = (children >> (2 * i)) & 3U;
      if (code == 0) continue;  // unknown
      const std::array<int, 3> child{corner[0] + ((i & 1) ? child_extent : 0),
                                     corner[1] + ((i & 2) ? child_extent : 0),
                                     corner[2] + ((i & 4) ? child_extent : 0)};
      if (code == 3) {
        if (depth + 1 == kTreeDepth)
          throw std::invalid_argument(
              "OctoMap binary data: the node at byte " + std::to_string(node_position) +
              " marks a single-voxel child as an inner node (OctoMap's trees have 16 levels)");
        inner_corners[static_cast<std::size_t>(inner++)] = child;
        continue;
      }
      leaves_.push_back({{child[0] - kKeyOfCellZero, child[1] - kKeyOfCellZero, child[2] - kKeyOfCellZero},
                         child_extent,
                         code == 2});
    }
    for (int k = 0; k < inner; ++k) read_node(inner_corners[static_cast<std::size_t>(k)], depth + 1);
  }

  std::string_view binary_;
  std::vector<OctomapLeaf>& leaves_;
  std::size_t position_ = 0;
};

}  // namespace

std::vector<OctomapLeaf> octomap_leaves(std::string_view binary) {
  std::vector<OctomapLeaf> leaves;
  if (binary.empty()) return leaves;
  StreamReader(binary, leaves).read_tree();
  return leaves;
}

}  // namespace canopy::planner
