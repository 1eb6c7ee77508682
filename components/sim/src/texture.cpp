#include "canopy/sim/texture.hpp"

#include <algorithm>
#include <cmath>

namespace canopy::sim {

namespace {

std::uint64_t mix(std::uint64_t x) {  // splitmix64 finaliser
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

double lattice(std::int64_t x, std::int64_t y, std::int64_t z, std::uint64_t seed) {
  const std::uint64_t h = mix(seed ^ mix(static_cast<std::uint64_t>(x) ^ mix(static_cast<std::uint64_t>(y) ^
                                                                             mix(static_cast<std::uint64_t>(z)))));
  return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);  // [0, 1)
}

double smooth(double t) { return t * t * (3 - 2 * t); }

// Trilinear value noise in [0, 1).
double value_noise(double x, double y, double z, std::uint64_t seed) {
  const double fx = std::floor(x), fy = std::floor(y), fz = std::floor(z);
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy), iz = static_cast<std::int64_t>(fz);
  const double tx = smooth(x - fx), ty = smooth(y - fy), tz = smooth(z - fz);
  double v = 0;
  for (int dz = 0; dz < 2; ++dz) {
    for (int dy = 0; dy < 2; ++dy) {
      for (int dx = 0; dx < 2; ++dx) {
        const double w = (dx ? tx : 1 - tx) * (dy ? ty : 1 - ty) * (dz ? tz : 1 - tz);
        v += w * lattice(ix + dx, iy + dy, iz + dz, seed);
      }
    }
  }
  return v;
}

double fractal(double x, double y, double z, std::uint64_t seed, int octaves) {
  double sum = 0, amplitude = 0.5, frequency = 1;
  for (int i = 0; i < octaves; ++i) {
    sum += amplitude * value_noise(x * frequency, y * frequency, z * frequency, seed + static_cast<std::uint64_t>(i));
    amplitude *= 0.5;
    frequency *= 2.0;
  }
  return sum;  // about [0, 1)
}

}  // namespace

double surface_intensity(const Eigen::Vector3d& p, Surface surface, int tree, std::uint64_t seed) {
  if (surface == Surface::ground) {
    // Leaf litter: blotches of 0.5 m, leaves of 5 cm, grain of 1 cm.
    const double blotch = value_noise(p.x() * 2, p.y() * 2, 0, seed ^ 0x11);
    const double leaves = fractal(p.x() * 20, p.y() * 20, 0, seed ^ 0x22, 3);
    return std::clamp(40 + 70 * blotch + 110 * (leaves - 0.25), 0.0, 255.0);
  }
  // Bark: strong vertical streaks (noise stretched along z) plus knots; a per-tree tone.
  const double tone = 0.8 + 0.4 * lattice(tree, 0, 0, seed ^ 0x33);
  const double streaks = fractal(p.x() * 25, p.y() * 25, p.z() * 3, seed ^ 0x44, 3);
  const double knots = value_noise(p.x() * 8, p.y() * 8, p.z() * 8, seed ^ 0x55);
  return std::clamp(tone * (30 + 150 * (streaks - 0.2) + 60 * (knots > 0.8 ? knots - 0.8 : 0) * 5), 0.0, 255.0);
}

double sky_intensity(const Eigen::Vector3d& d) { return std::clamp(200 + 40 * d.z(), 0.0, 255.0); }

}  // namespace canopy::sim
