// One depth frame's occupancy evidence in a submap's key space, computed without
// OctoMap's per-ray key sets: every end voxel once (OctoMap's discretize), a 3-D DDA
// (Amanatides & Woo) from the camera to each, and the free and occupied voxels
// de-duplicated in bitsets over the box the range can reach. A voxel both free and hit
// in one frame counts as hit (as OctoMap's computeUpdate). The result is sorted in the
// octree's depth-first order, so that one pass over the tree applies it.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <vector>

#include "canopy/submapper/submap_collection.hpp"

namespace canopy::submapper {

// An OctoMap key (x, y, z, 16 bits each) packed into the low 48 bits, the level bits
// interleaved from the root down (x lowest of each triple, as OctoMap's child index):
// ascending codes are the octree's depth-first order.
std::uint64_t morton_code(std::uint16_t x, std::uint16_t y, std::uint16_t z);
void morton_decode(std::uint64_t code, std::uint16_t& x, std::uint16_t& y, std::uint16_t& z);

struct FrameEvidence {
  std::vector<std::uint64_t> occupied;  // Morton codes, ascending
  std::vector<std::uint64_t> free;      // Morton codes, ascending, none of them occupied
  std::size_t points = 0;               // depth pixels used (valid, or beyond the range)
};

// How far from the submap's origin, on every axis, the camera may be for FrameCarver:
// the boxes its rays reach stay inside OctoMap's 16-bit key space.
double key_space_reach_m(double range_m, double resolution_m);

// Keeps its bitsets and lists between frames (cleared by what a frame set, not by size).
class FrameCarver {
 public:
  FrameCarver();
  ~FrameCarver();
  FrameCarver(const FrameCarver&) = delete;
  FrameCarver& operator=(const FrameCarver&) = delete;

  // The evidence of `image` seen from T_KC (camera in the submap's frame K) up to
  // `range_m`, every `stride`-th pixel, in the key space of an octree of `resolution_m`
  // with 16 levels (the camera within key_space_reach_m); valid until the next call.
  // `discretize`: one ray per end voxel; otherwise one ray per pixel (the same voxels,
  // more work).
  const FrameEvidence& carve(const DepthImage& image, const Eigen::Isometry3d& T_KC, double range_m,
                             double resolution_m, int stride, bool discretize);

 private:
  struct Scratch;
  std::unique_ptr<Scratch> scratch_;
};

}  // namespace canopy::submapper
