#include "canopy/depth/disparity_metrics.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace canopy::depth {

DisparityMetrics evaluate_disparity(const std::vector<float>& estimate, const std::vector<float>& truth,
                                    int width, int height, const std::vector<std::uint8_t>& non_occluded,
                                    int border) {
  const std::size_t n = static_cast<std::size_t>(width) * height;
  if (width <= 0 || height <= 0 || estimate.size() != n || truth.size() != n ||
      (!non_occluded.empty() && non_occluded.size() != n)) {
    throw std::invalid_argument("evaluate_disparity: estimate, ground truth and mask must all be " +
                                std::to_string(width) + "×" + std::to_string(height));
  }
  std::size_t known = 0, known_nonocc = 0, bad1 = 0, bad1_nonocc = 0, bad2 = 0, valid = 0;
  double abs_sum = 0;
  for (int y = border; y < height - border; ++y) {
    for (int x = border; x < width - border; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * width + x;
      if (!(truth[i] > 0)) continue;  // unknown ground truth
      const bool nonocc = non_occluded.empty() || non_occluded[i] != 0;
      const double error = std::isnan(estimate[i]) ? INFINITY : std::abs(estimate[i] - truth[i]);
      ++known;
      known_nonocc += nonocc;
      bad1 += error > 1;
      bad2 += error > 2;
      bad1_nonocc += nonocc && error > 1;
      if (std::isfinite(error)) {
        ++valid;
        abs_sum += error;
      }
    }
  }
  DisparityMetrics m;
  m.pixels = known;
  if (known == 0) return m;
  m.bad_1px = static_cast<double>(bad1) / known;
  m.bad_2px = static_cast<double>(bad2) / known;
  m.bad_1px_nonocc = known_nonocc > 0 ? static_cast<double>(bad1_nonocc) / known_nonocc : 0;
  m.mae_px = valid > 0 ? abs_sum / valid : 0;
  m.density = static_cast<double>(valid) / known;
  return m;
}

}  // namespace canopy::depth
