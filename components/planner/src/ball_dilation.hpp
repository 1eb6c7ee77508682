// Bit volumes with word-aligned x-rows, and their dilation by the clearance ball: the
// voxels from which a ball of radius r, centred anywhere inside the voxel, may reach a
// set voxel. Voxel offset d reaches when Σ g(d_i) ≤ ⌊(r/res)²⌋ with g(d) = max(0, |d| − 1)²
// (the ball ⊕ the 3×3×3 cube, conservative by at most one voxel).
//
// Why bits: for every (dy, dz) the offsets form one x-interval, so the dilation is an OR
// of whole rows, each first widened along x by that interval's half-width — 64 voxels
// per instruction instead of one min-plus per voxel and offset.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace canopy::planner {

class RowBits {
 public:
  RowBits() = default;
  // All bits `value`, over size[0] × size[1] × size[2] voxels (x fastest).
  RowBits(const std::array<int, 3>& size, bool value);

  const std::array<int, 3>& size() const { return size_; }
  std::size_t words_per_row() const { return words_per_row_; }
  std::vector<std::uint64_t> release() && { return std::move(words_); }

  std::uint64_t* row(int y, int z) { return words_.data() + row_offset(y, z); }
  const std::uint64_t* row(int y, int z) const { return words_.data() + row_offset(y, z); }
  bool test(int x, int y, int z) const { return ((row(y, z)[x >> 6] >> (x & 63)) & 1U) != 0; }
  // Sets (or clears) x in [x_begin, x_end) of row (y, z).
  void assign_run(int x_begin, int x_end, int y, int z, bool value);
  // Every bit flipped; the bits past size[0] in each row stay clear.
  void invert();
  // Clears the bits past size[0] in each row (after writing whole words).
  void clear_row_tails();
  std::size_t count() const;

 private:
  std::size_t row_offset(int y, int z) const {
    return (static_cast<std::size_t>(z) * static_cast<std::size_t>(size_[1]) + static_cast<std::size_t>(y)) *
           words_per_row_;
  }

  std::array<int, 3> size_{0, 0, 0};
  std::size_t words_per_row_ = 0;
  std::vector<std::uint64_t> words_;
};

// The voxels a ball of `radius_voxels` (in voxels, ≥ 0) centred anywhere in them reaches
// a set voxel of `blocking` from. Voxels outside the volume count as not set.
RowBits reached_by_ball(const RowBits& blocking, double radius_voxels);

}  // namespace canopy::planner
