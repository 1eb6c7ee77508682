// Procedural surface appearance: grey levels that are a function of the 3-D surface
// point only (seeded value noise), so a point looks the same from both cameras and
// over time and image features can be tracked. Bark has vertical streaks and knots;
// the ground is leaf litter at several scales; the sky is a smooth gradient.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "canopy/sim/world.hpp"

namespace canopy::sim {

// Intensity in [0, 255] of surface `surface` at point `p` (tree index for bark variety).
double surface_intensity(const Eigen::Vector3d& p, Surface surface, int tree, std::uint64_t seed);
// Intensity of the sky seen along unit direction `d`.
double sky_intensity(const Eigen::Vector3d& d);

}  // namespace canopy::sim
