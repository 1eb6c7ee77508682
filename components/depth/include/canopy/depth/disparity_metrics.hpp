// Stereo accuracy as the Middlebury benchmark (Scharstein & Szeliski 2002) and
// OpenCV's regression test measure it: on pixels with known ground truth, away from
// the image border, the fraction of "bad" pixels whose disparity error exceeds a
// threshold — invalid estimates count as bad — on all and on non-occluded pixels;
// plus the mean absolute error of the valid estimates and their density.
#pragma once

#include <cstdint>
#include <vector>

namespace canopy::depth {

struct DisparityMetrics {
  double bad_1px = 0;         // error > 1 px, all known pixels
  double bad_1px_nonocc = 0;  // error > 1 px, non-occluded known pixels (all when no mask)
  double bad_2px = 0;         // error > 2 px, all known pixels
  double mae_px = 0;          // mean |error| of valid estimates on known pixels
  double density = 0;         // valid estimates / known pixels
  std::size_t pixels = 0;     // known pixels evaluated
};

// `estimate` (NaN invalid) and `truth` (0 unknown) width × height; `non_occluded`
// empty or width × height (non-zero: not occluded); `border` pixels ignored on each
// side. Throws std::invalid_argument on mismatched sizes.
DisparityMetrics evaluate_disparity(const std::vector<float>& estimate, const std::vector<float>& truth,
                                    int width, int height, const std::vector<std::uint8_t>& non_occluded,
                                    int border);

}  // namespace canopy::depth
