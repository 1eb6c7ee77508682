// The estimator's keyframe covisibility graph and the submap subset P it selects
// (the paper's Section III-F): K = keyframes within `max_edges` edges of the current
// one (breadth-first), P = the submaps hosting a keyframe of K. A submap hosts the
// keyframes from its anchor up to the next submap's anchor: with a new submap every
// n keyframes the paper's "anchored to a keyframe in K" would miss submaps whose
// anchor is just out of reach while their other keyframes are covisible.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <vector>

namespace canopy::planner {

class CovisibilityGraph {
 public:
  void add_keyframe(std::uint64_t id) { edges_.try_emplace(id); }
  void add_edge(std::uint64_t a, std::uint64_t b);
  bool contains(std::uint64_t id) const { return edges_.contains(id); }
  std::size_t keyframes() const { return edges_.size(); }
  // Keyframes reachable from `from` over at most `max_edges` edges (including `from`).
  std::set<std::uint64_t> within(std::uint64_t from, int max_edges) const;

 private:
  std::map<std::uint64_t, std::set<std::uint64_t>> edges_;
};

// Submaps (id → anchor keyframe id) hosting one of `keyframes`, in id order.
std::vector<std::uint64_t> submaps_hosting(const std::map<std::uint64_t, std::uint64_t>& anchors,
                                           const std::set<std::uint64_t>& keyframes);

}  // namespace canopy::planner
