#include "canopy/planner/free_space_grid.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

#include "ball_dilation.hpp"
#include "octomap_leaves.hpp"

namespace canopy::planner {

namespace {

// What blocks a clearance ball, over the observed box grown by a margin of unknown
// voxels as wide as a ball plus one voxel (so that a query outside the grid cannot
// reach an occupied voxel inside it): for `safe` everything but free, for
// `unobstructed` only occupied.
struct BlockingVoxels {
  BlockingVoxels(const std::array<int, 3>& box_origin, const std::array<int, 3>& box_size, int margin) {
    for (int a = 0; a < 3; ++a) {
      origin[a] = box_origin[a] - margin;
      size[a] = box_size[a] + 2 * margin;
    }
    not_free = RowBits(size, true);
    occupied = RowBits(size, false);
  }

  // Marks x in [x_begin, x_end) of row (y, z), all in cell indices.
  void mark(int x_begin, int x_end, int y, int z, FreeSpaceGrid::Voxel state) {
    if (state == FreeSpaceGrid::Voxel::unknown) return;
    const int x0 = x_begin - origin[0], x1 = x_end - origin[0], gy = y - origin[1], gz = z - origin[2];
    not_free.assign_run(x0, x1, gy, gz, state != FreeSpaceGrid::Voxel::free);
    if (state == FreeSpaceGrid::Voxel::occupied) occupied.assign_run(x0, x1, gy, gz, true);
  }

  std::array<int, 3> origin{}, size{};
  RowBits not_free, occupied;
};

int margin_voxels(double clearance_m, double resolution_m) {
  return static_cast<int>(std::ceil(clearance_m / resolution_m)) + 1;
}

void check_options(double resolution_m, double clearance_m) {
  if (!(resolution_m > 0) || !(clearance_m >= 0))
    throw std::invalid_argument("FreeSpaceGrid: resolution must be > 0 and clearance >= 0");
}

// The voxels no blocking voxel's ball reaches, for both layers.
struct ClearBits {
  std::vector<std::uint64_t> safe, unobstructed;
  std::size_t safe_voxels = 0;
};
ClearBits clear_of(const BlockingVoxels& blocking, double radius_voxels) {
  RowBits safe = reached_by_ball(blocking.not_free, radius_voxels);
  RowBits unobstructed = reached_by_ball(blocking.occupied, radius_voxels);
  safe.invert();
  unobstructed.invert();
  const std::size_t safe_voxels = safe.count();
  return {std::move(safe).release(), std::move(unobstructed).release(), safe_voxels};
}

FreeSpaceGrid::Voxel voxel_of(const OctomapLeaf& leaf) {
  return leaf.occupied ? FreeSpaceGrid::Voxel::occupied : FreeSpaceGrid::Voxel::free;
}

}  // namespace

FreeSpaceGrid::FreeSpaceGrid(double resolution_m, const std::array<int, 3>& origin,
                             const std::array<int, 3>& size, std::vector<std::uint64_t> safe,
                             std::vector<std::uint64_t> unobstructed, std::size_t safe_voxels)
    : resolution_(resolution_m),
      inverse_resolution_(1.0 / resolution_m),
      origin_(origin),
      size_(size),
      row_bits_(static_cast<std::int64_t>((size[0] + 63) / 64) * 64),
      safe_(std::move(safe)),
      unobstructed_(std::move(unobstructed)),
      safe_count_(safe_voxels) {}

FreeSpaceGrid FreeSpaceGrid::from_voxels(const DenseVoxels& dense, double clearance_m) {
  check_options(dense.resolution_m, clearance_m);
  const std::size_t n = static_cast<std::size_t>(dense.size[0]) * dense.size[1] * dense.size[2];
  if (dense.voxels.size() != n)
    throw std::invalid_argument("FreeSpaceGrid: voxel count does not match the size");
  BlockingVoxels blocking(dense.origin_cell, dense.size, margin_voxels(clearance_m, dense.resolution_m));
  const Voxel* row = dense.voxels.data();
  for (int z = 0; z < dense.size[2]; ++z) {
    for (int y = 0; y < dense.size[1]; ++y, row += dense.size[0]) {
      for (int x = 0; x < dense.size[0];) {  // runs of one state
        int end = x + 1;
        while (end < dense.size[0] && row[end] == row[x]) ++end;
        blocking.mark(dense.origin_cell[0] + x, dense.origin_cell[0] + end, dense.origin_cell[1] + y,
                      dense.origin_cell[2] + z, row[x]);
        x = end;
      }
    }
  }
  ClearBits clear = clear_of(blocking, clearance_m / dense.resolution_m);
  return FreeSpaceGrid(dense.resolution_m, blocking.origin, blocking.size, std::move(clear.safe),
                       std::move(clear.unobstructed), clear.safe_voxels);
}

FreeSpaceGrid FreeSpaceGrid::from_octomap_binary(std::string_view data, double resolution_m,
                                                 double clearance_m) {
  check_options(resolution_m, clearance_m);
  const std::vector<OctomapLeaf> leaves = octomap_leaves(data);
  if (leaves.empty()) return from_voxels({.resolution_m = resolution_m}, clearance_m);
  std::array<int, 3> low{std::numeric_limits<int>::max(), std::numeric_limits<int>::max(),
                         std::numeric_limits<int>::max()};
  std::array<int, 3> high{std::numeric_limits<int>::min(), std::numeric_limits<int>::min(),
                          std::numeric_limits<int>::min()};
  for (const OctomapLeaf& leaf : leaves) {
    for (int a = 0; a < 3; ++a) {
      low[a] = std::min(low[a], leaf.cell[a]);
      high[a] = std::max(high[a], leaf.cell[a] + leaf.extent);
    }
  }
  const std::array<int, 3> box_size{high[0] - low[0], high[1] - low[1], high[2] - low[2]};
  // A submap spans tens of metres; a stream whose leaves span more would take more
  // memory than the planner has (a hostile one can reach 65536³ voxels).
  constexpr double kMaxVoxels = 1 << 28;
  if (static_cast<double>(box_size[0]) * box_size[1] * box_size[2] > kMaxVoxels)
    throw std::invalid_argument("FreeSpaceGrid: the octree's leaves span " + std::to_string(box_size[0]) +
                                " x " + std::to_string(box_size[1]) + " x " + std::to_string(box_size[2]) +
                                " voxels, more than the 2^28 a grid may hold");
  BlockingVoxels blocking(low, box_size, margin_voxels(clearance_m, resolution_m));
  for (const OctomapLeaf& leaf : leaves) {
    for (int z = leaf.cell[2]; z < leaf.cell[2] + leaf.extent; ++z)
      for (int y = leaf.cell[1]; y < leaf.cell[1] + leaf.extent; ++y)
        blocking.mark(leaf.cell[0], leaf.cell[0] + leaf.extent, y, z, voxel_of(leaf));
  }
  ClearBits clear = clear_of(blocking, clearance_m / resolution_m);
  return FreeSpaceGrid(resolution_m, blocking.origin, blocking.size, std::move(clear.safe),
                       std::move(clear.unobstructed), clear.safe_voxels);
}

Eigen::Vector3d FreeSpaceGrid::box_min() const {
  return Eigen::Vector3d(origin_[0], origin_[1], origin_[2]) * resolution_;
}

Eigen::Vector3d FreeSpaceGrid::box_max() const {
  return Eigen::Vector3d(origin_[0] + size_[0], origin_[1] + size_[1], origin_[2] + size_[2]) * resolution_;
}

}  // namespace canopy::planner
