#include "frame_carving.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>

namespace canopy::submapper {

namespace {

// Bit i of v moved to bit 3i.
std::uint64_t spread_bits(std::uint16_t v) {
  std::uint64_t x = v;
  x = (x | (x << 16)) & 0x0000FF0000FFull;
  x = (x | (x << 8)) & 0x00F00F00F00Full;
  x = (x | (x << 4)) & 0x0C30C30C30C3ull;
  x = (x | (x << 2)) & 0x249249249249ull;
  return x;
}

std::uint16_t gather_bits(std::uint64_t x) {
  x &= 0x249249249249ull;
  x = (x | (x >> 2)) & 0x0C30C30C30C3ull;
  x = (x | (x >> 4)) & 0x00F00F00F00Full;
  x = (x | (x >> 8)) & 0x0000FF0000FFull;
  x = (x | (x >> 16)) & 0x00000000FFFFull;
  return static_cast<std::uint16_t>(x);
}

constexpr int kTreeMaxVal = 32768;  // OctoMap's key of coordinate 0 (16 levels)

class KeySpace {
 public:
  explicit KeySpace(double resolution) : resolution_(resolution), factor_(1.0 / resolution) {}
  int key(double coordinate) const {
    return static_cast<int>(std::floor(factor_ * coordinate)) + kTreeMaxVal;
  }
  Eigen::Vector3i key(const Eigen::Vector3d& p) const { return {key(p.x()), key(p.y()), key(p.z())}; }
  double centre(int key) const { return (static_cast<double>(key - kTreeMaxVal) + 0.5) * resolution_; }
  Eigen::Vector3d centre(const Eigen::Vector3i& k) const {
    return {centre(k.x()), centre(k.y()), centre(k.z())};
  }
  double resolution() const { return resolution_; }

 private:
  double resolution_, factor_;
};

// The keys within reach of the range around the camera, one bit each, by a linear index
// (x fastest), so that a ray steps by ±1, ±side or ±side².
class KeyBox {
 public:
  // Centred on `centre` for a frame; the bits set for the previous frame are cleared
  // (by the indices that set them, not the whole box).
  void reset(const Eigen::Vector3i& centre, int half_width) {
    const int side = 2 * half_width + 1;
    if (side != side_) {
      side_ = side;
      bits_.assign((static_cast<std::size_t>(side_) * side_ * side_ + 63) / 64, 0);
    } else {
      for (const auto i : set_) bits_[static_cast<std::size_t>(i) >> 6] = 0;
    }
    set_.clear();
    low_ = centre.array() - half_width;
  }
  // For a key within half_width of the centre on every axis.
  std::int64_t index(const Eigen::Vector3i& key) const {
    const Eigen::Vector3i k = key - low_;
    return (static_cast<std::int64_t>(k.z()) * side_ + k.y()) * side_ + k.x();
  }
  std::int64_t stride(int axis) const {
    return axis == 0 ? 1 : axis == 1 ? side_ : std::int64_t{side_} * side_;
  }
  // Sets the bit; false when it was set already.
  bool insert(std::int64_t i) {
    std::uint64_t& word = bits_[static_cast<std::size_t>(i) >> 6];
    const std::uint64_t bit = std::uint64_t{1} << (i & 63);
    if (word & bit) return false;
    word |= bit;
    set_.push_back(i);
    return true;
  }
  bool contains(std::int64_t i) const { return (bits_[static_cast<std::size_t>(i) >> 6] >> (i & 63)) & 1; }
  std::uint64_t code(std::int64_t i) const {
    const auto x = static_cast<std::uint16_t>(low_.x() + i % side_);
    const auto y = static_cast<std::uint16_t>(low_.y() + i / side_ % side_);
    const auto z = static_cast<std::uint16_t>(low_.z() + i / (std::int64_t{side_} * side_));
    return morton_code(x, y, z);
  }

  const std::vector<std::int64_t>& set() const { return set_; }  // in the order set

 private:
  Eigen::Vector3i low_ = Eigen::Vector3i::Zero();
  int side_ = 0;
  std::vector<std::uint64_t> bits_;
  std::vector<std::int64_t> set_;
};

// The voxels a ray from `origin` to `end` passes before the end's voxel (OctoMap's
// computeRayKeys: the origin's voxel included, the end's not), both inside `box`.
template <class Visit>
void walk_ray(const KeySpace& space, const KeyBox& box, const Eigen::Vector3d& origin,
              const Eigen::Vector3d& end, Visit&& visit) {
  const Eigen::Vector3i first = space.key(origin), last = space.key(end);
  if (first == last) return;
  std::int64_t current = box.index(first);
  const std::int64_t last_index = box.index(last);
  visit(current);
  const Eigen::Vector3d direction = (end - origin).normalized();
  std::int64_t step[3];
  double t_max[3], t_delta[3];
  for (int i = 0; i < 3; ++i) {
    if (direction[i] != 0) {
      const int sign = direction[i] > 0 ? 1 : -1;
      step[i] = sign * box.stride(i);
      t_max[i] = (space.centre(first[i]) + sign * space.resolution() * 0.5 - origin[i]) / direction[i];
      t_delta[i] = space.resolution() / std::abs(direction[i]);
    } else {
      step[i] = 0;
      t_max[i] = t_delta[i] = std::numeric_limits<double>::max();
    }
  }
  // A ray crosses one face per voxel step: Σ|Δkey| steps reach the end's voxel (the
  // count also ends a ray that rounding steps past it, as OctoMap's length test does).
  for (int remaining = (last - first).cwiseAbs().sum(); --remaining > 0;) {
    const int dim = t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
    current += step[dim];
    t_max[dim] += t_delta[dim];
    if (current == last_index) return;
    visit(current);
  }
}

// Ascending, by least-significant-digit radix passes over the bits the codes differ in.
void sort_codes(std::vector<std::uint64_t>& codes) {
  if (codes.size() < 2) return;
  std::uint64_t differing = 0;
  for (const auto c : codes) differing |= c ^ codes.front();
  const int bits = std::bit_width(differing);
  constexpr int kDigit = 11;
  std::vector<std::uint64_t> buffer(codes.size());
  for (int shift = 0; shift < bits; shift += kDigit) {
    std::array<std::size_t, (1u << kDigit) + 1> count{};
    for (const auto c : codes) ++count[((c >> shift) & ((1u << kDigit) - 1)) + 1];
    for (std::size_t d = 1; d < count.size(); ++d) count[d] += count[d - 1];
    for (const auto c : codes) buffer[count[(c >> shift) & ((1u << kDigit) - 1)]++] = c;
    codes.swap(buffer);
  }
}

// Every voxel a ray within the range can reach, with a margin for end voxels' centres;
// the rays aimed twice the range away reach twice as far.
int box_half_width(double range_m, double resolution_m) {
  return static_cast<int>(std::ceil(range_m / resolution_m)) + 2;
}

}  // namespace

double key_space_reach_m(double range_m, double resolution_m) {
  return (kTreeMaxVal - 2 * (box_half_width(range_m, resolution_m) + 1)) * resolution_m;
}

std::uint64_t morton_code(std::uint16_t x, std::uint16_t y, std::uint16_t z) {
  return spread_bits(x) | (spread_bits(y) << 1) | (spread_bits(z) << 2);
}

void morton_decode(std::uint64_t code, std::uint16_t& x, std::uint16_t& y, std::uint16_t& z) {
  x = gather_bits(code);
  y = gather_bits(code >> 1);
  z = gather_bits(code >> 2);
}

struct FrameCarver::Scratch {
  KeyBox hit, passed, aimed;
  std::vector<Eigen::Vector3d> hit_ends, free_ends;
  FrameEvidence evidence;
};

FrameCarver::FrameCarver() : scratch_(std::make_unique<Scratch>()) {}
FrameCarver::~FrameCarver() = default;

const FrameEvidence& FrameCarver::carve(const DepthImage& image, const Eigen::Isometry3d& T_KC,
                                        double range_m, double resolution_m, int stride, bool discretize) {
  const KeySpace space(resolution_m);
  const Eigen::Matrix3d R = T_KC.rotation();
  const Eigen::Vector3d origin = T_KC.translation();
  const Eigen::Vector3i origin_key = space.key(origin);
  const int half_width = box_half_width(range_m, resolution_m);
  Scratch& s = *scratch_;
  s.hit.reset(origin_key, half_width);
  s.passed.reset(origin_key, half_width);
  s.aimed.reset(origin_key, 2 * half_width);
  s.hit_ends.clear();
  s.free_ends.clear();
  FrameEvidence& evidence = s.evidence;
  evidence.points = 0;

  // The rays' ends: a measured surface within the range (hit), or the point at the range
  // along a pixel whose depth is farther (+Inf: nothing in range; no hit).
  for (int v = 0; v < image.height; v += stride) {
    for (int u = 0; u < image.width; u += stride) {
      const float z = image.depth[static_cast<std::size_t>(v) * image.width + u];
      if (!(z > 0)) continue;  // NaN (no measurement) too
      ++evidence.points;
      const Eigen::Vector3d ray_K =
          R * Eigen::Vector3d((u - image.cx) / image.fx, (v - image.cy) / image.fy, 1.0);
      if (z * ray_K.norm() <= range_m + resolution_m) {  // false for +Inf
        // OctoMap's rule: with discretize, the end voxel's centre decides whether the
        // surface lies within the range.
        const Eigen::Vector3d end = ray_K * z + origin;
        const Eigen::Vector3i key = space.key(end);
        const Eigen::Vector3d target = discretize ? space.centre(key) : end;
        if ((target - origin).norm() <= range_m) {
          if (s.hit.insert(s.hit.index(key)) || !discretize) s.hit_ends.push_back(target);
          continue;
        }
      }
      // As OctoMap: the ray aimed at its voxel twice the range away (one ray per such
      // voxel with discretize: rays half a voxel apart at the range), cut at the range.
      const Eigen::Vector3d beyond = origin + ray_K.normalized() * (2 * range_m);
      const Eigen::Vector3i key = space.key(beyond);
      if (s.aimed.insert(s.aimed.index(key)) || !discretize) {
        const Eigen::Vector3d aim = discretize ? space.centre(key) : beyond;
        s.free_ends.push_back(origin + (aim - origin).normalized() * range_m);
      }
    }
  }
  const auto pass = [&](std::int64_t i) {
    if (!s.hit.contains(i)) s.passed.insert(i);
  };
  for (const auto& end : s.hit_ends) walk_ray(space, s.passed, origin, end, pass);
  for (const auto& end : s.free_ends) walk_ray(space, s.passed, origin, end, pass);
  evidence.occupied.clear();
  for (const auto i : s.hit.set()) evidence.occupied.push_back(s.hit.code(i));
  evidence.free.clear();
  for (const auto i : s.passed.set()) evidence.free.push_back(s.passed.code(i));
  sort_codes(evidence.occupied);
  sort_codes(evidence.free);
  return evidence;
}

}  // namespace canopy::submapper
