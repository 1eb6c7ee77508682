// What the vehicle can reach in known free space, cheaply: a breadth-first flood over a
// lattice of points from the start (6-connected, `lattice_m` apart), within an altitude
// band and a cube of `radius_m` around the start. Each point keeps the point it was
// reached from, so that a lattice path to it can be flown when the sampling planner
// finds none: every link of it is a valid segment, not only its ends (a link can pass
// through the corner of an obstacle's margin between two valid points, where a submap's
// voxels are not aligned with the lattice).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "canopy/planner/submap_space.hpp"

namespace canopy::planner {

struct FloodBounds {
  double lattice_m = 0.3;
  double radius_m = 25.0;
  double altitude_min_m = 0.5, altitude_max_m = 4.0;
};

struct ReachabilityFlood {
  std::vector<Eigen::Vector3d> points;  // the start first
  std::vector<std::size_t> parent;      // the point each was reached from
  std::vector<double> path_length_m;    // along the lattice path from the start
  // The lattice path start … points[i].
  std::vector<Eigen::Vector3d> path_to(std::size_t i) const;
};

ReachabilityFlood flood_reachable(const SubmapSpace& space, const Eigen::Vector3d& start,
                                  const FloodBounds& bounds);

}  // namespace canopy::planner
