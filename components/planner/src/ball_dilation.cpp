#include "ball_dilation.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>

namespace canopy::planner {

namespace {

int g(int d) {
  const int m = std::max(0, std::abs(d) - 1);
  return m * m;
}

// The largest |d| with g(d) ≤ budget (budget ≥ 0).
int half_width(int budget) {
  return 1 + static_cast<int>(std::floor(std::sqrt(static_cast<double>(budget))));
}

// out |= in shifted by s voxels towards higher x (s > 0) or lower x (s < 0), 0 < |s| < 64.
void or_shifted(std::uint64_t* out, const std::uint64_t* in, std::size_t words, int s) {
  if (s > 0) {
    for (std::size_t k = words; k-- > 0;) out[k] |= (in[k] << s) | (k > 0 ? in[k - 1] >> (64 - s) : 0);
  } else {
    const int r = -s;
    for (std::size_t k = 0; k < words; ++k)
      out[k] |= (in[k] >> r) | (k + 1 < words ? in[k + 1] << (64 - r) : 0);
  }
}

}  // namespace

RowBits::RowBits(const std::array<int, 3>& size, bool value) : size_(size) {
  for (const int n : size)
    if (n < 0) throw std::invalid_argument("RowBits: negative size");
  words_per_row_ = (static_cast<std::size_t>(size[0]) + 63) / 64;
  words_.assign(words_per_row_ * static_cast<std::size_t>(size[1]) * static_cast<std::size_t>(size[2]),
                value ? ~std::uint64_t{0} : 0);
  clear_row_tails();
}

void RowBits::assign_run(int x_begin, int x_end, int y, int z, bool value) {
  std::uint64_t* words = row(y, z);
  for (int x = x_begin; x < x_end;) {
    const int bit = x & 63, n = std::min(64 - bit, x_end - x);
    const std::uint64_t mask = (n == 64 ? ~std::uint64_t{0} : ((std::uint64_t{1} << n) - 1)) << bit;
    if (value)
      words[x >> 6] |= mask;
    else
      words[x >> 6] &= ~mask;
    x += n;
  }
}

void RowBits::invert() {
  for (std::uint64_t& w : words_) w = ~w;
  clear_row_tails();
}

std::size_t RowBits::count() const {
  std::size_t n = 0;
  for (const std::uint64_t w : words_) n += static_cast<std::size_t>(std::popcount(w));
  return n;
}

void RowBits::clear_row_tails() {
  const int tail = size_[0] & 63;
  if (tail == 0 || words_per_row_ == 0) return;
  const std::uint64_t keep = (std::uint64_t{1} << tail) - 1;
  for (std::size_t k = words_per_row_ - 1; k < words_.size(); k += words_per_row_) words_[k] &= keep;
}

RowBits reached_by_ball(const RowBits& blocking, double radius_voxels) {
  if (!(radius_voxels >= 0) || radius_voxels > 60)
    throw std::invalid_argument("reached_by_ball: the radius must lie in [0, 60] voxels");
  const auto& size = blocking.size();
  const int budget = static_cast<int>(std::floor(radius_voxels * radius_voxels));
  const int window = half_width(budget);
  const std::size_t words = blocking.words_per_row();
  // widened[w]: `blocking` dilated along x by ±w, for every half-width an offset needs.
  std::vector<RowBits> widened(static_cast<std::size_t>(window) + 1);
  widened[0] = blocking;
  for (int w = 1; w <= window; ++w) {
    widened[static_cast<std::size_t>(w)] = widened[static_cast<std::size_t>(w) - 1];
    RowBits& out = widened[static_cast<std::size_t>(w)];
    for (int z = 0; z < size[2]; ++z) {
      for (int y = 0; y < size[1]; ++y) {
        or_shifted(out.row(y, z), blocking.row(y, z), words, w);
        or_shifted(out.row(y, z), blocking.row(y, z), words, -w);
      }
    }
    out.clear_row_tails();
  }
  // The (dy, dz) offsets of the ball and the x half-width each allows.
  struct RowOffset {
    int dy, dz;
    std::size_t w;
  };
  std::vector<RowOffset> offsets;
  for (int dz = -window; dz <= window; ++dz)
    for (int dy = -window; dy <= window; ++dy)
      if (g(dy) + g(dz) <= budget)
        offsets.push_back({dy, dz, static_cast<std::size_t>(half_width(budget - g(dy) - g(dz)))});
  RowBits reached(size, false);
  for (int z = 0; z < size[2]; ++z) {
    for (int y = 0; y < size[1]; ++y) {
      std::uint64_t* out = reached.row(y, z);
      for (const RowOffset& o : offsets) {
        const int sy = y + o.dy, sz = z + o.dz;
        if (sy < 0 || sy >= size[1] || sz < 0 || sz >= size[2]) continue;
        const std::uint64_t* in = widened[o.w].row(sy, sz);
        for (std::size_t k = 0; k < words; ++k) out[k] |= in[k];
      }
    }
  }
  return reached;
}

}  // namespace canopy::planner
