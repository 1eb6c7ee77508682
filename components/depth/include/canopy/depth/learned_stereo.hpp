// Learned stereo (depth.onnx) through OpenCV DNN: a network that takes the rectified
// pair and returns disparity or depth.
//   Pre-processing: both images to grey, resized to the network's input size, each
//   pixel p → (p · scale − mean) / stddev, stacked as one NCHW tensor 1 × 2 × H × W
//   (channel 0 left, channel 1 right).
//   Post-processing: the first output, 1 × 1 × H × W (or 1 × H × W), times
//   `output_scale`, resized to the image size; disparity is also multiplied by the
//   width ratio (it was measured in network pixels).
// The model is loaded and checked — one inference on a blank input must give that
// output shape — when constructed, so a missing, unreadable or incompatible model is
// a clear error before the first frame. OpenCV stays in the implementation.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "canopy/depth/stereo_matcher.hpp"

namespace canopy::depth {

struct LearnedStereoOptions {
  std::string model_path;
  int input_width = 640, input_height = 480;
  double scale = 1.0 / 255.0, mean = 0.0, stddev = 1.0;
  std::string output = "disparity";  // or "depth" [m]
  double output_scale = 1.0;
  bool IsValid(std::string* error) const;
};

class LearnedStereo {
 public:
  // Throws std::invalid_argument naming the model and what is wrong with it.
  explicit LearnedStereo(const LearnedStereoOptions& options);
  ~LearnedStereo();
  LearnedStereo(const LearnedStereo&) = delete;
  LearnedStereo& operator=(const LearnedStereo&) = delete;

  // The network's output at the image size: disparity [px] or depth [m]; non-finite or
  // non-positive values become NaN.
  std::vector<float> infer(const ImageView8& left, const ImageView8& right);
  const LearnedStereoOptions& options() const { return options_; }

 private:
  struct Impl;
  LearnedStereoOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace canopy::depth
