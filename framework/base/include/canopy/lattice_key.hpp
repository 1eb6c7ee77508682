// One 64-bit key for a point of an integer 3-D lattice (voxel centres, flood-fill
// cells), for hash sets and maps: 21 bits per axis, so each coordinate must lie in
// [-2^20, 2^20) — ±1 048 576 cells, ±100 km at 0.1 m. Distinct points in that range
// have distinct keys.
#pragma once

#include <cstdint>

namespace canopy {

inline constexpr int kLatticeKeyLimit = 1 << 20;

constexpr std::uint64_t lattice_key(int x, int y, int z) {
  const auto bits = [](int v) {
    return static_cast<std::uint64_t>(static_cast<std::uint32_t>(v + kLatticeKeyLimit)) & 0x1fffff;
  };
  return bits(x) | (bits(y) << 21) | (bits(z) << 42);
}

}  // namespace canopy
