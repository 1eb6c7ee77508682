#include "batch_octree.hpp"

#include <algorithm>

namespace canopy::submapper {

void BatchOcTree::apply(const FrameEvidence& evidence) {
  // One sequence in depth-first order (the two lists are disjoint and each sorted).
  updates_.clear();
  updates_.reserve(evidence.free.size() + evidence.occupied.size());
  const float miss = getProbMissLog(), hit = getProbHitLog();
  auto f = evidence.free.begin(), o = evidence.occupied.begin();
  while (f != evidence.free.end() || o != evidence.occupied.end()) {
    if (o == evidence.occupied.end() || (f != evidence.free.end() && *f < *o)) {
      updates_.push_back({*f++, miss});
    } else {
      updates_.push_back({*o++, hit});
    }
  }
  if (updates_.empty()) return;
  bool created = false;
  if (root == nullptr) {
    root = new octomap::OcTreeNode();
    ++tree_size;
    created = true;
  }
  apply_below(root, created, 0, updates_.data(), updates_.data() + updates_.size());
  size_changed = true;
}

void BatchOcTree::apply_below(octomap::OcTreeNode* node, bool just_created, unsigned depth,
                              const Update* begin, const Update* end) {
  if (depth == tree_depth) {  // a leaf: the one update of its voxel
    const float value =
        std::clamp(node->getLogOdds() + begin->log_odds, clamping_thres_min, clamping_thres_max);
    node->setLogOdds(value);
    return;
  }
  const unsigned shift = 3 * (tree_depth - 1 - depth);
  for (const Update* first = begin; first != end;) {
    const unsigned child = static_cast<unsigned>(first->code >> shift) & 7;
    const Update* last = first;
    while (last != end && (static_cast<unsigned>(last->code >> shift) & 7) == child) ++last;
    bool created = false;
    if (!nodeChildExists(node, child)) {
      // A pruned node's children start from its value; a new node's from unknown.
      if (!nodeHasChildren(node) && !just_created) {
        expandNode(node);
      } else {
        createNodeChild(node, child);
        created = true;
      }
    }
    apply_below(getNodeChild(node, child), created, depth + 1, first, last);
    first = last;
  }
  if (!pruneNode(node)) node->updateOccupancyChildren();
}

}  // namespace canopy::submapper
