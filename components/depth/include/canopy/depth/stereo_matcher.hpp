// Classical stereo depth (depth.sgbm): OpenCV's semi-global block matching
// (Hirschmüller 2008) on a rectified pair, optional left-right consistency check and
// WLS filtering (opencv_ximgproc), sub-pixel disparity, then metric depth
// z = fx · baseline / d with REP 117 conventions (NaN invalid, +Inf beyond range).
// OpenCV stays in the implementation.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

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
