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
    o.mode = ctx.param("mode", "3way", "SGBM variant", Bounds::one_of({"sgbm", "hh", "3way", "hh4"}));
    o.min_disparity = ctx.param<int>("min_disparity", 0, "smallest disparity [px]", Bounds::range(-256, 256));
    o.num_disparities = ctx.param<int>("num_disparities", 64, "disparity range [px], a multiple of 16",
                                       Bounds::range(16, 512));
    o.block_size = ctx.param<int>("block_size", 5, "matching block size [px], odd", Bounds::range(1, 51));
    o.p1 = ctx.param<int>("p1", 0, "smoothness penalty for ±1 px changes (0: 8·channels·block²)",
                          Bounds::at_least(0));
    o.p2 = ctx.param<int>("p2", 0, "penalty for larger changes (0: 32·channels·block²)", Bounds::at_least(0));
    o.disp12_max_diff = ctx.param<int>("disp12_max_diff", 1, "left-right check tolerance [px] (< 0: off)",
                                       Bounds::range(-1, 1000));
    o.pre_filter_cap = ctx.param<int>("pre_filter_cap", 63, "prefilter clipping", Bounds::range(0, 255));
    o.uniqueness_ratio =
        ctx.param<int>("uniqueness_ratio", 10, "margin of the best match [%]", Bounds::range(0, 100));
    o.speckle_window = ctx.param<int>("speckle_window", 100, "largest speckle removed [px] (0: off)",
                                      Bounds::range(0, 100000));
    o.speckle_range =
        ctx.param<int>("speckle_range", 32, "disparity variation within a speckle", Bounds::range(0, 1000));
    o.wls = ctx.param("wls", false, "weighted-least-squares filtering with a right matcher (denser, slower)");
    o.wls_lambda = ctx.param("wls_lambda", 8000.0, "WLS smoothness", Bounds::at_least(0));
    o.wls_sigma = ctx.param("wls_sigma", 1.5, "WLS edge sensitivity", Bounds::at_least(0));
    o.downscale =
        ctx.param("downscale", 1.0, "match at this fraction of the resolution", Bounds::range(0.25, 1));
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
