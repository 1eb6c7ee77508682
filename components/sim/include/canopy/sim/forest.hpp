// The simulated forest: vertical trunks on flat ground, placed by seeded
// Poisson-disk sampling (Bridson 2007, "Fast Poisson disk sampling in arbitrary
// dimensions") thinned to the requested density, with a clear start zone. The same
// options and seed give the same forest on every machine.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "canopy/fields.hpp"

namespace canopy::sim {

struct ForestOptions {
  double size_m = 128.0;             // square side; the world spans [-size/2, size/2]² around the origin
  double trees_per_hectare = 378.0;  // the paper's simulated forest (620 trees on 16,384 m²)
  double radius_min_m = 0.08;        // trunk radii, uniform in [min, max]
  double radius_max_m = 0.35;
  double min_spacing_m = 2.0;  // between trunk axes; must allow the density
  double height_min_m = 10.0;  // trunk heights, uniform in [min, max]
  double height_max_m = 20.0;
  double start_x_m = 0.0;  // centre of the tree-free start zone
  double start_y_m = 0.0;
  double clear_radius_m = 3.0;  // no trunk axis closer than this to the start
  std::uint64_t seed = 1;

  bool IsValid(std::string* error) const;
  // All but the start zone's centre, which is the simulator's start.
  template <class Visit>
  void visit_fields(Visit&& visit) {
    visit(field("size_m", size_m, "side of the square world [m]", Bounds::at_least(1)));
    visit(field("trees_per_hectare", trees_per_hectare, "trunk density", Bounds::range(0, 5000)));
    visit(field("radius_min_m", radius_min_m, "smallest trunk radius [m]", Bounds::range(0.01, 2)));
    visit(field("radius_max_m", radius_max_m, "largest trunk radius [m]", Bounds::range(0.01, 2)));
    visit(field("height_min_m", height_min_m, "lowest trunk [m]", Bounds::range(0.5, 200)));
    visit(field("height_max_m", height_max_m, "highest trunk [m]", Bounds::range(0.5, 200)));
    visit(field("min_spacing_m", min_spacing_m, "minimum distance between trunks [m]",
                Bounds::range(0.1, 100)));
    visit(field("clear_radius_m", clear_radius_m, "tree-free radius around the start [m]",
                Bounds::range(0, 100)));
    visit(field("seed", seed, "seed of the forest layout", Bounds::at_least(0)));
  }
};

struct Tree {
  double x, y;    // trunk axis in the world frame W [m]
  double radius;  // [m]
  double height;  // [m], from the ground (z = 0)
};

struct Forest {
  ForestOptions options;
  std::vector<Tree> trees;
  double trees_per_hectare() const;  // as generated
};

// Throws std::invalid_argument when the options are invalid or cannot reach the
// density at the requested spacing.
Forest generate_forest(const ForestOptions& options);

// "x,y,radius,height" with a header line.
std::string trees_csv(const Forest& forest);
// ASCII PLY triangle mesh of the trunks (closed cylinders, `segments` around) and
// the ground square, for point-to-mesh evaluation.
std::string world_ply(const Forest& forest, int segments = 16);

}  // namespace canopy::sim
