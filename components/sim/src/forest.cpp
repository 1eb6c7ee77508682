#include "canopy/sim/forest.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>

namespace canopy::sim {

bool ForestOptions::IsValid(std::string* error) const {
  const auto fail = [error](const auto&... parts) { return invalid(error, "ForestOptions: ", parts...); };
  if (!(size_m > 0)) return fail("size_m must be > 0, got ", size_m);
  if (!(trees_per_hectare >= 0)) return fail("trees_per_hectare must be >= 0, got ", trees_per_hectare);
  if (!(radius_min_m > 0 && radius_max_m >= radius_min_m))
    return fail("need 0 < radius_min_m <= radius_max_m, got ", radius_min_m, " and ", radius_max_m);
  if (!(height_min_m > 0 && height_max_m >= height_min_m))
    return fail("need 0 < height_min_m <= height_max_m, got ", height_min_m, " and ", height_max_m);
  if (!(min_spacing_m > 2 * radius_max_m))
    return fail("min_spacing_m must exceed 2 * radius_max_m (trunks overlap), got ", min_spacing_m, " and ",
                radius_max_m);
  if (!(clear_radius_m >= 0)) return fail("clear_radius_m must be >= 0, got ", clear_radius_m);
  // A Poisson-disk packing holds about 0.6 / spacing² points per m²; ask for at most 80 % of it.
  const double max_per_hectare = 0.8 * 0.6 / (min_spacing_m * min_spacing_m) * 1e4;
  if (trees_per_hectare > max_per_hectare) {
    return fail("trees_per_hectare ", trees_per_hectare, " is too dense for min_spacing_m ", min_spacing_m,
                " (at most about ", static_cast<int>(max_per_hectare), ")");
  }
  return true;
}

double Forest::trees_per_hectare() const {
  return static_cast<double>(trees.size()) / (options.size_m * options.size_m) * 1e4;
}

namespace {

// Bridson's algorithm over the square [lo, hi]²: points at least `r` apart.
std::vector<std::pair<double, double>> poisson_disk(double lo, double hi, double r, std::mt19937_64& rng) {
  const double cell = r / std::sqrt(2.0);
  const int n = static_cast<int>(std::ceil((hi - lo) / cell));
  std::vector<int> grid(static_cast<std::size_t>(n) * n, -1);
  std::vector<std::pair<double, double>> points;
  std::vector<int> active;
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  auto cell_of = [&](double v) { return std::clamp(static_cast<int>((v - lo) / cell), 0, n - 1); };
  auto add = [&](double x, double y) {
    points.emplace_back(x, y);
    active.push_back(static_cast<int>(points.size()) - 1);
    grid[static_cast<std::size_t>(cell_of(y)) * n + cell_of(x)] = static_cast<int>(points.size()) - 1;
  };
  add(lo + uniform(rng) * (hi - lo), lo + uniform(rng) * (hi - lo));
  constexpr int kAttempts = 30;
  while (!active.empty()) {
    const std::size_t pick =
        static_cast<std::size_t>(uniform(rng) * static_cast<double>(active.size())) % active.size();
    const auto [px, py] = points[static_cast<std::size_t>(active[pick])];
    bool placed = false;
    for (int attempt = 0; attempt < kAttempts && !placed; ++attempt) {
      const double angle = 2 * std::numbers::pi * uniform(rng);
      const double distance = r * (1.0 + uniform(rng));
      const double x = px + distance * std::cos(angle), y = py + distance * std::sin(angle);
      if (x < lo || x >= hi || y < lo || y >= hi) continue;
      const int cx = cell_of(x), cy = cell_of(y);
      bool far = true;
      for (int gy = std::max(0, cy - 2); gy <= std::min(n - 1, cy + 2) && far; ++gy) {
        for (int gx = std::max(0, cx - 2); gx <= std::min(n - 1, cx + 2) && far; ++gx) {
          const int other = grid[static_cast<std::size_t>(gy) * n + gx];
          if (other < 0) continue;
          const auto [ox, oy] = points[static_cast<std::size_t>(other)];
          far = (ox - x) * (ox - x) + (oy - y) * (oy - y) >= r * r;
        }
      }
      if (far) {
        add(x, y);
        placed = true;
      }
    }
    if (!placed) {
      active[pick] = active.back();
      active.pop_back();
    }
  }
  return points;
}

}  // namespace

Forest generate_forest(const ForestOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  std::mt19937_64 rng(options.seed);
  const double half = options.size_m / 2;
  auto candidates = poisson_disk(-half, half, options.min_spacing_m, rng);
  std::erase_if(candidates, [&](const auto& p) {
    return std::hypot(p.first - options.start_x_m, p.second - options.start_y_m) < options.clear_radius_m;
  });
  std::shuffle(candidates.begin(), candidates.end(), rng);
  const auto wanted = static_cast<std::size_t>(
      std::llround(options.trees_per_hectare * options.size_m * options.size_m / 1e4));
  if (wanted > candidates.size()) {
    throw std::invalid_argument("ForestOptions: cannot place " + std::to_string(wanted) +
                                " trees at spacing " + std::to_string(options.min_spacing_m) + " m (only " +
                                std::to_string(candidates.size()) + " fit); lower min_spacing_m");
  }
  candidates.resize(wanted);
  std::sort(candidates.begin(), candidates.end());  // stable order for files and tests
  Forest forest{options, {}};
  std::uniform_real_distribution<double> radius(options.radius_min_m, options.radius_max_m);
  std::uniform_real_distribution<double> height(options.height_min_m, options.height_max_m);
  for (const auto& [x, y] : candidates) forest.trees.push_back({x, y, radius(rng), height(rng)});
  return forest;
}

std::string trees_csv(const Forest& forest) {
  std::ostringstream out;
  out.precision(6);
  out << std::fixed << "x,y,radius,height\n";
  for (const auto& t : forest.trees) out << t.x << ',' << t.y << ',' << t.radius << ',' << t.height << '\n';
  return out.str();
}

std::string world_ply(const Forest& forest, int segments) {
  std::ostringstream vertices, faces;
  vertices.precision(4);
  vertices << std::fixed;
  std::size_t vertex_count = 0, face_count = 0;
  const double half = forest.options.size_m / 2;
  for (const auto& [x, y] : {std::pair{-half, -half}, {half, -half}, {half, half}, {-half, half}}) {
    vertices << x << ' ' << y << " 0\n";
  }
  faces << "3 0 1 2\n3 0 2 3\n";
  vertex_count = 4;
  face_count = 2;
  for (const auto& t : forest.trees) {
    const std::size_t base = vertex_count;
    for (int i = 0; i < segments; ++i) {
      const double a = 2 * std::numbers::pi * i / segments;
      const double vx = t.x + t.radius * std::cos(a), vy = t.y + t.radius * std::sin(a);
      vertices << vx << ' ' << vy << " 0\n" << vx << ' ' << vy << ' ' << t.height << '\n';
    }
    vertices << t.x << ' ' << t.y << ' ' << t.height << '\n';  // top centre
    vertex_count += 2 * static_cast<std::size_t>(segments) + 1;
    for (int i = 0; i < segments; ++i) {
      const std::size_t b0 = base + 2 * i, t0 = b0 + 1;
      const std::size_t b1 = base + 2 * ((i + 1) % segments), t1 = b1 + 1;
      faces << "3 " << b0 << ' ' << b1 << ' ' << t1 << "\n3 " << b0 << ' ' << t1 << ' ' << t0 << '\n';
      faces << "3 " << t0 << ' ' << t1 << ' ' << base + 2 * segments << '\n';
      face_count += 3;
    }
  }
  std::ostringstream out;
  out << "ply\nformat ascii 1.0\ncomment Canopy simulated forest (trunks and ground), metres, world frame W\n"
      << "element vertex " << vertex_count << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "element face " << face_count << "\nproperty list uchar int vertex_indices\nend_header\n"
      << vertices.str() << faces.str();
  return out.str();
}

}  // namespace canopy::sim
