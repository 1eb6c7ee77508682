// Maps for the planner tests: dense voxel boxes with known contents, and a small
// simulated forest mapped with ground-truth depth through the real submapper.
#pragma once

#include <Eigen/Geometry>
#include <functional>

#include "canopy/planner/free_space_grid.hpp"
#include "canopy/planner/submap_space.hpp"
#include "canopy/sim/forest.hpp"

namespace canopy::planner::test {

// A box of voxels [lo, hi) (cell indices), each free unless `occupied(centre)`.
inline FreeSpaceGrid::DenseVoxels dense_box(const Eigen::Vector3i& lo, const Eigen::Vector3i& hi,
                                            double resolution,
                                            const std::function<bool(const Eigen::Vector3d&)>& occupied) {
  FreeSpaceGrid::DenseVoxels d;
  d.resolution_m = resolution;
  for (int a = 0; a < 3; ++a) {
    d.origin_cell[a] = lo[a];
    d.size[a] = hi[a] - lo[a];
  }
  d.voxels.resize(static_cast<std::size_t>(d.size[0]) * d.size[1] * d.size[2]);
  std::size_t i = 0;
  for (int z = lo.z(); z < hi.z(); ++z)
    for (int y = lo.y(); y < hi.y(); ++y)
      for (int x = lo.x(); x < hi.x(); ++x) {
        const Eigen::Vector3d c((x + 0.5) * resolution, (y + 0.5) * resolution, (z + 0.5) * resolution);
        d.voxels[i++] = occupied(c) ? FreeSpaceGrid::Voxel::occupied : FreeSpaceGrid::Voxel::free;
      }
  return d;
}

// The forest of `trees`, seen with ground-truth depth from a ring of poses around the
// origin, integrated by the submapper into `submaps` submaps (each with its own frame
// K), and handed to `space`.
void map_forest(const sim::Forest& forest, int submaps, SubmapSpace& space);

// Horizontal distance from the segment a–b to the vertical line through (x, y).
double distance_to_axis(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double x, double y);

}  // namespace canopy::planner::test
