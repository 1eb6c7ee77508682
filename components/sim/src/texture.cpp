#include "canopy/sim/texture.hpp"

#include <algorithm>
#include <cmath>

namespace canopy::sim {

namespace {

// A lattice value in [0, 1): one multiply-xorshift round over the combined coordinates.
double lattice(std::int64_t x, std::int64_t y, std::int64_t z, std::uint64_t seed) {
  std::uint64_t h = seed ^ (static_cast<std::uint64_t>(x) * 0x9e3779b97f4a7c15ULL) ^
                    (static_cast<std::uint64_t>(y) * 0xc2b2ae3d27d4eb4fULL) ^
                    (static_cast<std::uint64_t>(z) * 0x165667b19e3779f9ULL);
  h = (h ^ (h >> 31)) * 0xd6e8feb86659fd93ULL;
  h ^= h >> 32;
  return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);
}

double smooth(double t) { return t * t * (3 - 2 * t); }

// Bilinear value noise on the plane, in [0, 1).
double value_noise_2d(double x, double y, std::uint64_t seed) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy);
  const double tx = smooth(x - fx), ty = smooth(y - fy);
  const double a = lattice(ix, iy, 0, seed), b = lattice(ix + 1, iy, 0, seed);
  const double c = lattice(ix, iy + 1, 0, seed), d = lattice(ix + 1, iy + 1, 0, seed);
  return (a + (b - a) * tx) * (1 - ty) + (c + (d - c) * tx) * ty;
}

// Trilinear value noise in [0, 1).
double value_noise(double x, double y, double z, std::uint64_t seed) {
  const double fz = std::floor(z);
  const double tz = smooth(z - fz);
  const auto iz = static_cast<std::uint64_t>(static_cast<std::int64_t>(fz));
  const double lower = value_noise_2d(x, y, seed ^ (iz * 0x94d049bb133111ebULL));
  const double upper = value_noise_2d(x, y, seed ^ ((iz + 1) * 0x94d049bb133111ebULL));
  return lower + (upper - lower) * tz;
}

double fractal_2d(double x, double y, std::uint64_t seed, int octaves) {
  double sum = 0, amplitude = 0.5, frequency = 1;
  for (int i = 0; i < octaves; ++i) {
    sum += amplitude * value_noise_2d(x * frequency, y * frequency, seed + static_cast<std::uint64_t>(i));
    amplitude *= 0.5;
    frequency *= 2.0;
  }
  return sum;
}

double fractal(double x, double y, double z, std::uint64_t seed, int octaves) {
  double sum = 0, amplitude = 0.5, frequency = 1;
  for (int i = 0; i < octaves; ++i) {
    sum += amplitude *
           value_noise(x * frequency, y * frequency, z * frequency, seed + static_cast<std::uint64_t>(i));
    amplitude *= 0.5;
    frequency *= 2.0;
  }
  return sum;  // about [0, 1)
}

}  // namespace

double surface_intensity(const Eigen::Vector3d& p, Surface surface, int tree, std::uint64_t seed) {
  if (surface == Surface::ground) {
    // Leaf litter: blotches of 0.5 m, leaves of 5 cm, grain of 1 cm.
    const double blotch = value_noise_2d(p.x() * 2, p.y() * 2, seed ^ 0x11);
    const double leaves = fractal_2d(p.x() * 20, p.y() * 20, seed ^ 0x22, 3);
    return std::clamp(40 + 70 * blotch + 110 * (leaves - 0.25), 0.0, 255.0);
  }
  // Bark: strong vertical streaks (noise stretched along z) plus knots; a per-tree tone.
  const double tone = 0.8 + 0.4 * lattice(tree, 0, 0, seed ^ 0x33);
  const double streaks = fractal(p.x() * 25, p.y() * 25, p.z() * 3, seed ^ 0x44, 2);
  const double knots = value_noise(p.x() * 8, p.y() * 8, p.z() * 8, seed ^ 0x55);
  return std::clamp(tone * (30 + 150 * (streaks - 0.2) + 60 * (knots > 0.8 ? knots - 0.8 : 0) * 5), 0.0,
                    255.0);
}

double sky_intensity(const Eigen::Vector3d& d) { return std::clamp(200 + 40 * d.z(), 0.0, 255.0); }

}  // namespace canopy::sim
