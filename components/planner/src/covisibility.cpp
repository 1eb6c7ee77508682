#include "canopy/planner/covisibility.hpp"

#include <algorithm>
#include <deque>
#include <utility>

namespace canopy::planner {

void CovisibilityGraph::add_edge(std::uint64_t a, std::uint64_t b) {
  if (a == b) return;
  edges_[a].insert(b);
  edges_[b].insert(a);
}

std::set<std::uint64_t> CovisibilityGraph::within(std::uint64_t from, int max_edges) const {
  std::set<std::uint64_t> reached{from};
  std::deque<std::pair<std::uint64_t, int>> queue{{from, 0}};
  while (!queue.empty()) {
    const auto [id, depth] = queue.front();
    queue.pop_front();
    if (depth == max_edges) continue;
    const auto it = edges_.find(id);
    if (it == edges_.end()) continue;
    for (const std::uint64_t next : it->second) {
      if (reached.insert(next).second) queue.emplace_back(next, depth + 1);
    }
  }
  return reached;
}

std::vector<std::uint64_t> submaps_hosting(const std::map<std::uint64_t, std::uint64_t>& anchors,
                                           const std::set<std::uint64_t>& keyframes) {
  // Submaps in anchor order: submap i hosts keyframes in [anchor_i, anchor_{i+1}).
  std::vector<std::pair<std::uint64_t, std::uint64_t>> by_anchor;  // (anchor, id)
  for (const auto& [id, anchor] : anchors) by_anchor.emplace_back(anchor, id);
  std::sort(by_anchor.begin(), by_anchor.end());
  std::vector<std::uint64_t> hosting;
  for (std::size_t i = 0; i < by_anchor.size(); ++i) {
    const auto first = keyframes.lower_bound(by_anchor[i].first);
    const bool last = i + 1 == by_anchor.size();
    if (first != keyframes.end() && (last || *first < by_anchor[i + 1].first))
      hosting.push_back(by_anchor[i].second);
  }
  std::sort(hosting.begin(), hosting.end());
  return hosting;
}

}  // namespace canopy::planner
