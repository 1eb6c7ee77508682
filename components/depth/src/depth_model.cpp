#include "canopy/depth/depth_model.hpp"

#include <cmath>
#include <limits>

namespace canopy::depth {

bool DepthModelOptions::IsValid(std::string* error) const {
  if (!(stddev_per_m2 >= 0) || !(max_depth_m >= 0)) {
    if (error != nullptr) *error = "DepthModelOptions: stddev_per_m2 and max_depth_m must be >= 0";
    return false;
  }
  return true;
}

void apply_depth_model(std::span<float> depth, const DepthModelOptions& options, std::mt19937_64& rng) {
  constexpr float kFar = std::numeric_limits<float>::infinity();
  std::normal_distribution<double> normal(0.0, 1.0);
  for (float& z : depth) {
    if (std::isnan(z) || z == kFar) continue;
    if (options.max_depth_m > 0 && z > options.max_depth_m) {
      z = kFar;
      continue;
    }
    if (options.stddev_per_m2 > 0) {
      const double noisy = z + options.stddev_per_m2 * z * z * normal(rng);
      z = noisy > 0 ? static_cast<float>(noisy) : std::numeric_limits<float>::quiet_NaN();
    }
  }
}

}  // namespace canopy::depth
