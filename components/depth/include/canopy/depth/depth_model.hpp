// A noise model for ground-truth depth (depth.truth): stereo depth error grows with
// the square of the distance (σ_z = k·z² for disparity noise σ_d: k = σ_d / (f·b)),
// and depth beyond a range can be cut (the paper maps up to 6.5 m). Depth images follow
// ROS REP 117: NaN = no valid measurement, +Inf = nothing within range (the ray is free).
#pragma once

#include <cstdint>
#include <random>
#include <span>
#include <string>

namespace canopy::depth {

struct DepthModelOptions {
  double stddev_per_m2 = 0.0;  // k in σ_z = k·z² [1/m]; 0 = exact depth
  double max_depth_m = 0.0;    // farther values become +Inf (nothing within range); 0 = keep all
  bool IsValid(std::string* error) const;
};

// Applies the model in place; NaN and +Inf stay. Uses `rng` for the noise.
void apply_depth_model(std::span<float> depth, const DepthModelOptions& options, std::mt19937_64& rng);

}  // namespace canopy::depth
