// One submap of the collection: its keyframe, pose, version and OctoMap (private to
// the core's sources, so that OctoMap's headers stay out of the public ones).
#pragma once

#include <optional>
#include <utility>

#include "batch_octree.hpp"
#include "canopy/submapper/submap_collection.hpp"

namespace canopy::submapper {

struct SubmapCollection::Submap {
  Submap(std::uint64_t id_, std::uint64_t anchor, const Eigen::Isometry3d& pose, double resolution)
      : id(id_), anchor_state(anchor), T_WK(pose), tree(resolution) {}
  std::uint64_t id;
  std::uint64_t anchor_state;
  Eigen::Isometry3d T_WK;
  std::uint32_t version = 0;
  bool frozen = false;
  BatchOcTree tree;
  // OctoMap's memoryUsage() walks the whole tree: kept for the version it was taken at,
  // so that a status of all submaps costs the changed ones only.
  mutable std::optional<std::pair<std::uint32_t, std::size_t>> memory;
};

}  // namespace canopy::submapper
