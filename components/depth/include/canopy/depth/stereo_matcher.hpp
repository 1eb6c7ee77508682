// Classical stereo depth (depth.sgbm): OpenCV's semi-global block matching
// (Hirschmüller 2008) on a rectified pair, optional left-right consistency check and
// WLS filtering (opencv_ximgproc), sub-pixel disparity, then metric depth
// z = fx · baseline / d with REP 117 conventions (NaN invalid, +Inf beyond range).
// OpenCV stays in the implementation.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "canopy/fields.hpp"

namespace canopy::depth {

// A borrowed 8-bit image, 1 (grey) or 3 (BGR) channels, rows `step` bytes apart.
struct ImageView8 {
  int width = 0, height = 0, channels = 1;
  std::size_t step = 0;
  const std::uint8_t* data = nullptr;
};

struct SgbmOptions {
  std::string mode = "3way";  // sgbm (5 directions), hh (full 8-direction DP), 3way, hh4
  int min_disparity = 0;
  int num_disparities = 64;  // a multiple of 16
  int block_size = 5;        // odd
  int p1 = 0, p2 = 0;        // smoothness penalties; 0: 8·cn·b² and 32·cn·b²
  int disp12_max_diff = 1;   // OpenCV's own left-right check [px] (< 0: off)
  int pre_filter_cap = 63;
  int uniqueness_ratio = 10;  // [%]
  int speckle_window = 100;   // 0: no speckle filter
  int speckle_range = 32;     // largest disparity step inside one speckle (OpenCV multiplies it by 16)
  bool wls = false;           // weighted-least-squares filter with the right matcher (ximgproc)
  double wls_lambda = 8000, wls_sigma = 1.5;
  double downscale = 1.0;  // match at this fraction of the resolution (0.25 … 1), upsample the result
  bool IsValid(std::string* error) const;
  template <class Visit>
  void visit_fields(Visit&& visit) {
    visit(field("mode", mode, "SGBM variant", Bounds::one_of({"sgbm", "hh", "3way", "hh4"})));
    visit(field("min_disparity", min_disparity, "smallest disparity [px]", Bounds::range(-256, 256)));
    visit(field("num_disparities", num_disparities, "disparity range [px], a multiple of 16",
                Bounds::range(16, 512)));
    visit(field("block_size", block_size, "matching block size [px], odd", Bounds::range(1, 51)));
    visit(
        field("p1", p1, "smoothness penalty for ±1 px changes (0: 8·channels·block²)", Bounds::at_least(0)));
    visit(field("p2", p2, "penalty for larger changes (0: 32·channels·block²)", Bounds::at_least(0)));
    visit(field("disp12_max_diff", disp12_max_diff, "left-right check tolerance [px] (< 0: off)",
                Bounds::range(-1, 1000)));
    visit(field("pre_filter_cap", pre_filter_cap, "prefilter clipping", Bounds::range(0, 255)));
    visit(field("uniqueness_ratio", uniqueness_ratio, "margin of the best match [%]", Bounds::range(0, 100)));
    visit(field("speckle_window", speckle_window, "largest speckle removed [px] (0: off)",
                Bounds::range(0, 100000)));
    visit(field("speckle_range", speckle_range, "disparity variation within a speckle",
                Bounds::range(0, 1000)));
    visit(field("wls", wls, "weighted-least-squares filtering with a right matcher (denser, slower)"));
    visit(field("wls_lambda", wls_lambda, "WLS smoothness", Bounds::at_least(0)));
    visit(field("wls_sigma", wls_sigma, "WLS edge sensitivity", Bounds::at_least(0)));
    visit(field("downscale", downscale, "match at this fraction of the resolution", Bounds::range(0.25, 1)));
  }
};

class StereoMatcher {
 public:
  // Throws std::invalid_argument with the reason for invalid options.
  explicit StereoMatcher(const SgbmOptions& options);
  ~StereoMatcher();
  StereoMatcher(const StereoMatcher&) = delete;
  StereoMatcher& operator=(const StereoMatcher&) = delete;

  // Disparity of the left image in pixels (sub-pixel, 1/16 steps), NaN where invalid;
  // width × height, row-major. Throws std::invalid_argument when the images differ in
  // size or channels, or are empty.
  std::vector<float> disparity(const ImageView8& left, const ImageView8& right);
  const SgbmOptions& options() const { return options_; }

 private:
  struct Impl;
  SgbmOptions options_;
  Impl* impl_;
};

// Depth along the optical axis from disparity: z = fx · baseline / d; d ≤ 0 or NaN →
// NaN; z > max_range (when > 0) → +Inf (REP 117: nothing within range).
std::vector<float> depth_from_disparity(const std::vector<float>& disparity, double fx, double baseline_m,
                                        double max_range_m);

}  // namespace canopy::depth
