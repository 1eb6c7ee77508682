#include "canopy/planner/reachability_flood.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <unordered_set>

#include "canopy/lattice_key.hpp"

namespace canopy::planner {

std::vector<Eigen::Vector3d> ReachabilityFlood::path_to(std::size_t i) const {
  std::vector<Eigen::Vector3d> path{points[i]};
  for (; i != 0; i = parent[i]) path.push_back(points[parent[i]]);
  std::reverse(path.begin(), path.end());
  return path;
}

ReachabilityFlood flood_reachable(const SubmapSpace& space, const Eigen::Vector3d& start,
                                  const FloodBounds& bounds) {
  const double step = bounds.lattice_m;
  const int radius = static_cast<int>(bounds.radius_m / step);
  // Lattice points decided for good: reached, or not valid themselves. A valid point
  // whose link from one neighbour is not valid stays open to the others.
  std::unordered_set<std::uint64_t> settled{lattice_key(0, 0, 0)};
  std::vector<std::array<int, 3>> queue{{0, 0, 0}};
  ReachabilityFlood flood{{start}, {0}, {0.0}};
  constexpr std::array<std::array<int, 3>, 6> kSteps{
      {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}}};
  for (std::size_t head = 0; head < queue.size(); ++head) {
    for (const auto& d : kSteps) {
      const std::array<int, 3> n{queue[head][0] + d[0], queue[head][1] + d[1], queue[head][2] + d[2]};
      if (std::abs(n[0]) > radius || std::abs(n[1]) > radius || std::abs(n[2]) > radius) continue;
      const std::uint64_t key = lattice_key(n[0], n[1], n[2]);
      if (settled.contains(key)) continue;
      const Eigen::Vector3d p = start + step * Eigen::Vector3d(n[0], n[1], n[2]);
      if (p.z() < bounds.altitude_min_m || p.z() > bounds.altitude_max_m || !space.point_valid(p)) {
        settled.insert(key);
        continue;
      }
      if (!space.segment_valid(flood.points[head], p)) continue;
      settled.insert(key);
      queue.push_back(n);
      flood.points.push_back(p);
      flood.parent.push_back(head);  // queue and points share their indices
      flood.path_length_m.push_back(flood.path_length_m[head] + step);
    }
  }
  return flood;
}

}  // namespace canopy::planner
