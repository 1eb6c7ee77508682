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

#include "canopy/fields.hpp"

namespace canopy::depth {

struct LearnedStereoOptions {
  std::string model_path;
  int input_width = 640, input_height = 480;
  double scale = 1.0 / 255.0, mean = 0.0, stddev = 1.0;
  std::string output = "disparity";  // or "depth" [m]
  double output_scale = 1.0;
  bool IsValid(std::string* error) const;
  template <class Visit>
  void visit_fields(Visit&& visit) {
    visit(field("model_path", model_path, "the ONNX model (input 1×2×H×W grey left/right, output 1×1×H×W)"));
    visit(field("input.width", input_width, "network input width [px]", Bounds::range(1, 8192)));
    visit(field("input.height", input_height, "network input height [px]", Bounds::range(1, 8192)));
    visit(field("input.scale", scale, "pixel × scale …", Bounds::at_least(0)));
    visit(field("input.mean", mean, "… − mean …"));
    visit(field("input.stddev", stddev, "… / stddev", Bounds::at_least(0)));
    visit(field("output.kind", output, "what the network returns", Bounds::one_of({"disparity", "depth"})));
    visit(field("output.scale", output_scale, "multiplies the network's output", Bounds::at_least(0)));
  }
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
