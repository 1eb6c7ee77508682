// One submap's navigable space for collision checking, precomputed once per submap
// version: a bit per voxel, set when a ball of the clearance radius centred anywhere
// in that voxel lies entirely in observed free voxels (unknown is never free).
//
// How: the non-free voxels (occupied, and unknown — including everything outside the
// observed box) are dilated by the set of voxel offsets d a ball centred anywhere in a
// voxel can reach, Σ max(0, |d_i| − 1)² · res² ≤ r² (the ball ⊕ the 3×3×3 cube), as
// ORs of bit rows. The test is conservative by at most one voxel, never optimistic.
// A query is one bit lookup.
// A second bit per voxel says the ball reaches no observed *occupied* voxel (unknown
// allowed), for the vehicle's own neighbourhood, which its forward camera cannot see.
// The OctoMap stream is read directly; no OctoMap type is in this interface.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <string_view>
#include <vector>

namespace canopy::planner {

class FreeSpaceGrid {
 public:
  // Voxel states of a dense box of voxels (x fastest), for building grids without OctoMap.
  enum class Voxel : std::uint8_t { unknown, free, occupied };
  struct DenseVoxels {
    double resolution_m = 0.1;
    std::array<int, 3> origin_cell{0, 0, 0};  // cell index of voxel (0, 0, 0): centre (c + 0.5)·res
    std::array<int, 3> size{0, 0, 0};
    std::vector<Voxel> voxels;
  };

  FreeSpaceGrid() = default;
  static FreeSpaceGrid from_voxels(const DenseVoxels& voxels, double clearance_m);
  // From OctoMap's binary stream (octomap_msgs binary data) of a tree at `resolution_m`.
  // Throws std::invalid_argument when the data does not parse.
  static FreeSpaceGrid from_octomap_binary(std::string_view data, double resolution_m, double clearance_m);

  // The ball of the clearance radius around p (in the submap frame) is observed free.
  bool safe(const Eigen::Vector3d& p) const {
    const std::int64_t i = index_of(p);
    return i >= 0 && bit(safe_, i);
  }
  // No observed occupied voxel reaches the ball around p; true outside the grid.
  bool unobstructed(const Eigen::Vector3d& p) const {
    const std::int64_t i = index_of(p);
    if (i == kOutside) return true;
    return i >= 0 && bit(unobstructed_, i);
  }
  Eigen::Vector3d box_min() const;  // of the voxels held, in the submap frame
  Eigen::Vector3d box_max() const;
  std::size_t safe_voxels() const { return safe_count_; }
  std::size_t memory_bytes() const { return (safe_.size() + unobstructed_.size()) * sizeof(std::uint64_t); }

 private:
  // From the bits (rows of whole words) of voxels whose clearance ball is observed free,
  // and of those it keeps off observed occupied voxels.
  FreeSpaceGrid(double resolution_m, const std::array<int, 3>& origin, const std::array<int, 3>& size,
                std::vector<std::uint64_t> safe, std::vector<std::uint64_t> unobstructed,
                std::size_t safe_voxels);

  static constexpr std::int64_t kOutside = -1, kNotANumber = -2;
  static bool bit(const std::vector<std::uint64_t>& words, std::int64_t i) {
    return ((words[static_cast<std::size_t>(i) >> 6] >> (i & 63)) & 1U) != 0;
  }
  // Bit index: rows of x start at whole words, row_bits_ bits apart.
  std::int64_t index_of(const Eigen::Vector3d& p) const {
    std::array<std::int64_t, 3> cell{};
    for (int a = 0; a < 3; ++a) {
      const double c = std::floor(p[a] * inverse_resolution_) - origin_[a];
      if (std::isnan(c)) return kNotANumber;
      if (!(c >= 0 && c < size_[a])) return kOutside;
      cell[a] = static_cast<std::int64_t>(c);
    }
    return (cell[2] * size_[1] + cell[1]) * row_bits_ + cell[0];
  }

  double resolution_ = 0.1, inverse_resolution_ = 10;
  std::array<int, 3> origin_{0, 0, 0};
  std::array<int, 3> size_{0, 0, 0};
  std::int64_t row_bits_ = 0;
  std::vector<std::uint64_t> safe_, unobstructed_;
  std::size_t safe_count_ = 0;
};

}  // namespace canopy::planner
