#include "canopy/lattice_key.hpp"

#include <gtest/gtest.h>

#include <unordered_set>

namespace canopy {
namespace {

TEST(LatticeKey, DistinctPointsHaveDistinctKeys) {
  std::unordered_set<std::uint64_t> keys;
  for (int x = -3; x <= 3; ++x)
    for (int y = -3; y <= 3; ++y)
      for (int z = -3; z <= 3; ++z)
        EXPECT_TRUE(keys.insert(lattice_key(x, y, z)).second) << x << ' ' << y << ' ' << z;
  // The range's ends, on every axis: no wrap-around onto the other end or another axis.
  constexpr int lo = -kLatticeKeyLimit, hi = kLatticeKeyLimit - 1;
  for (const int v : {lo, hi}) {
    EXPECT_TRUE(keys.insert(lattice_key(v, 0, 0)).second);
    EXPECT_TRUE(keys.insert(lattice_key(0, v, 0)).second);
    EXPECT_TRUE(keys.insert(lattice_key(0, 0, v)).second);
  }
  EXPECT_NE(lattice_key(lo, hi, lo), lattice_key(hi, lo, hi));
}

}  // namespace
}  // namespace canopy
