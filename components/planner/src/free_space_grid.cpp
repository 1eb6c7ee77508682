#include "canopy/planner/free_space_grid.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <bit>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace canopy::planner {

namespace {

// out[x] = min(out[x], in[x] + add): the inner loop of every pass, on distinct rows.
void min_plus(std::uint16_t* __restrict out, const std::uint16_t* __restrict in, std::size_t n,
              std::uint16_t add) {
  for (std::size_t x = 0; x < n; ++x) out[x] = std::min(out[x], static_cast<std::uint16_t>(in[x] + add));
}

// Which voxels a clearance ball anywhere inside them may reach a blocking voxel from:
// voxel offset d reaches when Σ g(d_i) ≤ (r/res)² with g(d) = max(0, |d| − 1)² (the
// ball ⊕ the 3×3×3 cube). The sum is separable, so three min-plus passes (one per
// axis, each over a window of ±(⌊r/res⌋ + 1)) give min over blocking voxels of Σ g
// exactly; each pass works on whole contiguous x-rows, so it vectorises.
std::vector<std::uint8_t> reach_of(const std::vector<std::uint8_t>& blocking, const std::array<int, 3>& size,
                                   double radius_voxels) {
  const int window = static_cast<int>(std::floor(radius_voxels)) + 1;
  const auto g = [](int d) {
    const int m = std::max(0, std::abs(d) - 1);
    return static_cast<std::uint16_t>(m * m);
  };
  const std::uint16_t cap = static_cast<std::uint16_t>(g(window + 1));  // "farther than the window"
  const std::size_t nx = size[0], ny = size[1], nz = size[2], plane = nx * ny;
  std::vector<std::uint16_t> cost(nx * ny * nz), next(cost.size());
  for (std::size_t i = 0; i < cost.size(); ++i) cost[i] = blocking[i] ? 0 : cap;
  // x: shifted copies of each row.
  for (std::size_t row = 0; row < ny * nz; ++row) {
    const std::uint16_t* in = cost.data() + row * nx;
    std::uint16_t* out = next.data() + row * nx;
    std::copy_n(in, nx, out);
    for (int d = -window; d <= window; ++d) {
      if (d == 0 || std::abs(d) >= static_cast<int>(nx)) continue;
      const std::uint16_t add = g(d);
      const std::size_t lo = d < 0 ? static_cast<std::size_t>(-d) : 0, hi = d < 0 ? nx : nx - d;
      min_plus(out + lo, in + lo + d, hi - lo, add);
    }
  }
  cost.swap(next);
  // y then z: whole x-rows (for y) and whole planes (for z) at a time.
  auto pass = [&](std::size_t count, std::size_t stride, std::size_t length, std::size_t outer_count,
                  std::size_t outer_stride) {
    for (std::size_t o = 0; o < outer_count; ++o) {
      for (std::size_t q = 0; q < count; ++q) {
        std::uint16_t* out = next.data() + o * outer_stride + q * stride;
        std::fill_n(out, length, cap);
        for (int d = -window; d <= window; ++d) {
          const long r = static_cast<long>(q) + d;
          if (r < 0 || r >= static_cast<long>(count)) continue;
          const std::uint16_t* in = cost.data() + o * outer_stride + static_cast<std::size_t>(r) * stride;
          const std::uint16_t add = g(d);
          min_plus(out, in, length, add);
        }
      }
    }
    cost.swap(next);
  };
  pass(ny, nx, nx, nz, plane);
  pass(nz, plane, plane, 1, 0);
  // Costs are whole numbers: compare with the whole part of (r/res)².
  const auto limit = static_cast<std::uint16_t>(
      std::min(std::floor(radius_voxels * radius_voxels), static_cast<double>(cap)));
  std::vector<std::uint8_t> reached(cost.size());
  for (std::size_t i = 0; i < cost.size(); ++i) reached[i] = cost[i] <= limit ? 1 : 0;
  return reached;
}

}  // namespace

FreeSpaceGrid FreeSpaceGrid::from_voxels(const DenseVoxels& dense, double clearance_m) {
  if (!(dense.resolution_m > 0) || !(clearance_m >= 0))
    throw std::invalid_argument("FreeSpaceGrid: resolution must be > 0 and clearance >= 0");
  const std::size_t n = static_cast<std::size_t>(dense.size[0]) * dense.size[1] * dense.size[2];
  if (dense.voxels.size() != n)
    throw std::invalid_argument("FreeSpaceGrid: voxel count does not match the size");
  FreeSpaceGrid grid;
  grid.resolution_ = dense.resolution_m;
  grid.inverse_resolution_ = 1.0 / dense.resolution_m;
  // Unknown around the box, as wide as a clearance ball plus one voxel, so that a query
  // outside the grid cannot reach an occupied voxel inside it.
  const int pad = static_cast<int>(std::ceil(clearance_m / dense.resolution_m)) + 1;
  for (int a = 0; a < 3; ++a) {
    grid.origin_[a] = dense.origin_cell[a] - pad;
    grid.size_[a] = dense.size[a] + 2 * pad;
  }
  const auto& size = grid.size_;
  const std::size_t total = static_cast<std::size_t>(size[0]) * size[1] * size[2];
  // Blocking voxels: for `safe` everything but free (the padding is unknown), for
  // `unobstructed` only occupied.
  std::vector<std::uint8_t> not_free(total, 1), occupied(total, 0);
  for (int z = 0; z < dense.size[2]; ++z) {
    for (int y = 0; y < dense.size[1]; ++y) {
      const Voxel* in =
          dense.voxels.data() + (static_cast<std::size_t>(z) * dense.size[1] + y) * dense.size[0];
      const std::size_t out = (static_cast<std::size_t>(z + pad) * size[1] + (y + pad)) * size[0] + pad;
      for (int x = 0; x < dense.size[0]; ++x) {
        not_free[out + x] = in[x] == Voxel::free ? 0 : 1;
        occupied[out + x] = in[x] == Voxel::occupied ? 1 : 0;
      }
    }
  }
  const double radius_voxels = clearance_m * grid.inverse_resolution_;
  auto clear_bits = [&](const std::vector<std::uint8_t>& blocking) {
    const std::vector<std::uint8_t> reached = reach_of(blocking, size, radius_voxels);
    std::vector<std::uint64_t> clear((total + 63) / 64, 0);
    for (std::size_t i = 0; i < total; ++i) clear[i >> 6] |= std::uint64_t{reached[i] == 0} << (i & 63);
    return clear;
  };
  grid.safe_ = clear_bits(not_free);
  grid.unobstructed_ = clear_bits(occupied);
  for (const std::uint64_t word : grid.safe_)
    grid.safe_count_ += static_cast<std::size_t>(std::popcount(word));
  return grid;
}

FreeSpaceGrid FreeSpaceGrid::from_octomap_binary(const std::string& data, double resolution_m,
                                                 double clearance_m) {
  octomap::OcTree tree(resolution_m);
  std::istringstream in(data);
  if (!data.empty() && !tree.readBinaryData(in))  // an empty tree writes no data
    throw std::invalid_argument("FreeSpaceGrid: the OctoMap binary data does not parse");
  DenseVoxels dense;
  dense.resolution_m = resolution_m;
  if (tree.size() == 0) return from_voxels(dense, clearance_m);
  const int max_depth = static_cast<int>(tree.getTreeDepth());
  constexpr int kKeyOffset = 32768;  // OctoMap's key of cell 0
  std::array<int, 3> low{std::numeric_limits<int>::max(), std::numeric_limits<int>::max(),
                         std::numeric_limits<int>::max()};
  std::array<int, 3> high{std::numeric_limits<int>::min(), std::numeric_limits<int>::min(),
                          std::numeric_limits<int>::min()};
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    const octomap::OcTreeKey corner = it.getIndexKey();
    const int extent = 1 << (max_depth - static_cast<int>(it.getDepth()));
    for (int a = 0; a < 3; ++a) {
      low[a] = std::min(low[a], corner[a] - kKeyOffset);
      high[a] = std::max(high[a], corner[a] - kKeyOffset + extent);
    }
  }
  for (int a = 0; a < 3; ++a) {
    dense.origin_cell[a] = low[a];
    dense.size[a] = high[a] - low[a];
  }
  dense.voxels.assign(static_cast<std::size_t>(dense.size[0]) * dense.size[1] * dense.size[2],
                      Voxel::unknown);
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    const Voxel state = tree.isNodeOccupied(*it) ? Voxel::occupied : Voxel::free;
    const octomap::OcTreeKey corner = it.getIndexKey();
    const int extent = 1 << (max_depth - static_cast<int>(it.getDepth()));
    const int x0 = corner[0] - kKeyOffset - low[0], y0 = corner[1] - kKeyOffset - low[1],
              z0 = corner[2] - kKeyOffset - low[2];
    for (int z = z0; z < z0 + extent; ++z) {
      for (int y = y0; y < y0 + extent; ++y) {
        const std::size_t row = (static_cast<std::size_t>(z) * dense.size[1] + y) * dense.size[0];
        std::fill_n(dense.voxels.begin() + static_cast<std::ptrdiff_t>(row + x0), extent, state);
      }
    }
  }
  return from_voxels(dense, clearance_m);
}

Eigen::Vector3d FreeSpaceGrid::box_min() const {
  return Eigen::Vector3d(origin_[0], origin_[1], origin_[2]) * resolution_;
}

Eigen::Vector3d FreeSpaceGrid::box_max() const {
  return Eigen::Vector3d(origin_[0] + size_[0], origin_[1] + size_[1], origin_[2] + size_[2]) * resolution_;
}

}  // namespace canopy::planner
