// depth.sgbm — stereo depth by OpenCV's semi-global block matching.
//   inputs:  stereo (canopy_msgs/msg/StereoFrame): rectified mono8 (or bgr8) pair with its
//            calibration (fx from left_info.p[0], baseline from -right_info.p[3] / p[0])
//   outputs: depth  (canopy_msgs/msg/DepthFrame: 32FC1 metres with left_info; NaN invalid,
//            +Inf beyond max_depth_m),
//            with the stereo frame's stamp
#include <optional>

#include "canopy/depth/stereo_matcher.hpp"
#include "stereo_depth_component.hpp"

namespace canopy::depth {

class SgbmDepthComponent final : public StereoDepthComponent {
 public:
  void start() override { matcher_.emplace(options_); }

 private:
  void configure_method(Context& ctx) override {
    SgbmOptions& o = options_;
    ctx.params(o);
    std::string error;
    if (!o.IsValid(&error)) throw std::invalid_argument(error);
  }

  std::vector<float> depth_of(const canopy_msgs::msg::StereoFrame& frame,
                              const StereoCalibration& calibration, double max_depth_m) override {
    return depth_from_disparity(
        matcher_->disparity(view_of(frame.left(), "left"), view_of(frame.right(), "right")), calibration.fx,
        calibration.baseline_m, max_depth_m);
  }

  SgbmOptions options_;
  std::optional<StereoMatcher> matcher_;
};

}  // namespace canopy::depth

CANOPY_REGISTER_COMPONENT(
    canopy::depth::SgbmDepthComponent, "depth.sgbm",
    "Stereo depth by OpenCV semi-global block matching (3-way), optional WLS filtering");
