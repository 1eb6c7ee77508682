#include "ball_dilation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace canopy::planner {
namespace {

// The definition, voxel by voxel: some set voxel lies at an offset d with
// Σ max(0, |d_i| − 1)² ≤ ⌊r²⌋.
bool reached_by_definition(const RowBits& blocking, double radius, int x, int y, int z) {
  const int budget = static_cast<int>(std::floor(radius * radius));
  const auto g = [](int d) { return std::max(0, std::abs(d) - 1) * std::max(0, std::abs(d) - 1); };
  const auto& n = blocking.size();
  const int w = static_cast<int>(std::floor(radius)) + 1;
  for (int dz = -w; dz <= w; ++dz)
    for (int dy = -w; dy <= w; ++dy)
      for (int dx = -w; dx <= w; ++dx) {
        const int sx = x + dx, sy = y + dy, sz = z + dz;
        if (sx < 0 || sy < 0 || sz < 0 || sx >= n[0] || sy >= n[1] || sz >= n[2]) continue;
        if (g(dx) + g(dy) + g(dz) <= budget && blocking.test(sx, sy, sz)) return true;
      }
  return false;
}

TEST(RowBits, RunsSetAndClearAcrossWordsAndRowTailsStayClear) {
  RowBits bits({130, 2, 1}, false);
  EXPECT_EQ(bits.words_per_row(), 3u);
  bits.assign_run(60, 129, 1, 0, true);
  EXPECT_EQ(bits.count(), 69u);
  EXPECT_FALSE(bits.test(59, 1, 0));
  EXPECT_TRUE(bits.test(60, 1, 0));
  EXPECT_TRUE(bits.test(128, 1, 0));
  EXPECT_FALSE(bits.test(129, 1, 0));
  bits.assign_run(64, 128, 1, 0, false);
  EXPECT_EQ(bits.count(), 5u);
  bits.invert();  // 2 × 130 voxels, 5 set before
  EXPECT_EQ(bits.count(), 255u);
  EXPECT_EQ(RowBits({130, 2, 1}, true).count(), 260u);
}

// Sparse random voxels in odd-sized volumes (rows of one, two and three words), at
// radii from zero to past a word's worth of neighbours along y and z.
TEST(ReachedByBall, MatchesTheDefinitionVoxelForVoxel) {
  std::mt19937 rng(7);
  for (const auto& [size, radius] : std::vector<std::pair<std::array<int, 3>, double>>{
           {{37, 11, 9}, 0.0}, {{70, 9, 8}, 1.5}, {{140, 12, 10}, 3.51}, {{65, 17, 13}, 5.2}}) {
    RowBits blocking(size, false);
    std::uniform_int_distribution<int> x(0, size[0] - 1), y(0, size[1] - 1), z(0, size[2] - 1);
    for (int k = 0; k < 10; ++k) {  // single voxels and short runs
      const int x0 = x(rng);
      blocking.assign_run(x0, std::min(size[0], x0 + 1 + k % 3 * 2), y(rng), z(rng), true);
    }
    blocking.assign_run(0, 1, 0, 0, true);  // both corners
    blocking.assign_run(size[0] - 1, size[0], size[1] - 1, size[2] - 1, true);
    const RowBits reached = reached_by_ball(blocking, radius);
    int mismatches = 0;
    for (int zz = 0; zz < size[2]; ++zz)
      for (int yy = 0; yy < size[1]; ++yy)
        for (int xx = 0; xx < size[0]; ++xx)
          mismatches += reached.test(xx, yy, zz) != reached_by_definition(blocking, radius, xx, yy, zz);
    EXPECT_EQ(mismatches, 0) << "radius " << radius << ", " << size[0] << " voxels per row";
    // No bit past the row's end.
    RowBits flipped = reached;
    flipped.invert();
    EXPECT_EQ(flipped.count() + reached.count(),
              static_cast<std::size_t>(size[0]) * static_cast<std::size_t>(size[1] * size[2]));
  }
}

TEST(ReachedByBall, RefusesARadiusItCannotShiftBy) {
  const RowBits blocking({8, 8, 8}, false);
  EXPECT_THROW(reached_by_ball(blocking, -1), std::invalid_argument);
  EXPECT_THROW(reached_by_ball(blocking, std::nan("")), std::invalid_argument);
  EXPECT_THROW(reached_by_ball(blocking, 61), std::invalid_argument);
}

}  // namespace
}  // namespace canopy::planner
