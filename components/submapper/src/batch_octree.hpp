// OctoMap's occupancy octree with one more way in: a frame's evidence (frame_carving.hpp)
// applied in one depth-first pass, so each touched node is visited once per frame instead
// of once per voxel below it, with OctoMap's semantics otherwise — log-odds hit and miss,
// clamping, children of a pruned node inheriting its value, inner nodes the maximum of
// their children, and pruning of eight equal leaves.
#pragma once

#include <octomap/OcTree.h>

#include "frame_carving.hpp"

namespace canopy::submapper {

class BatchOcTree : public octomap::OcTree {
 public:
  using octomap::OcTree::OcTree;
  void apply(const FrameEvidence& evidence);

 private:
  struct Update {
    std::uint64_t code;
    float log_odds;
  };
  void apply_below(octomap::OcTreeNode* node, bool just_created, unsigned depth, const Update* begin,
                   const Update* end);
  std::vector<Update> updates_;  // reused between frames
};

}  // namespace canopy::submapper
