// depth.onnx — learned stereo through OpenCV DNN (pre- and post-processing in
// canopy/depth/learned_stereo.hpp). The model is loaded and checked in configure, so
// `canopy check` already reports a missing, unreadable or incompatible model.
//   inputs:  stereo (canopy_msgs/msg/StereoFrame): rectified pair with its calibration
//   outputs: depth  (canopy_msgs/msg/DepthFrame: 32FC1 metres with left_info; NaN invalid,
//            +Inf beyond max_depth_m)
#include <cmath>
#include <limits>
#include <optional>

#include "canopy/depth/learned_stereo.hpp"
#include "stereo_depth_component.hpp"

namespace canopy::depth {

class OnnxDepthComponent final : public StereoDepthComponent {
  void configure_method(Context& ctx) override {
    LearnedStereoOptions o;
    ctx.params(o);
    network_.emplace(o);  // throws with the reason: at configure time, not at the first frame
  }

  std::vector<float> depth_of(const canopy_msgs::msg::StereoFrame& frame,
                              const StereoCalibration& calibration, double max_depth_m) override {
    std::vector<float> map = network_->infer(view_of(frame.left(), "left"), view_of(frame.right(), "right"));
    if (network_->options().output == "disparity") {
      map = depth_from_disparity(map, calibration.fx, calibration.baseline_m, max_depth_m);
    } else if (max_depth_m > 0) {
      for (float& z : map)
        if (z > max_depth_m) z = std::numeric_limits<float>::infinity();
    }
    return map;
  }

  std::optional<LearnedStereo> network_;
};

}  // namespace canopy::depth

CANOPY_REGISTER_COMPONENT(canopy::depth::OnnxDepthComponent, "depth.onnx",
                          "Learned stereo depth from an ONNX model through OpenCV DNN");
