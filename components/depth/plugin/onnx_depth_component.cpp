// depth.onnx — learned stereo through OpenCV DNN (pre- and post-processing in
// canopy/depth/learned_stereo.hpp). The model is loaded and checked in configure, so
// `canopy check` already reports a missing, unreadable or incompatible model.
//   inputs:  stereo (canopy_msgs/msg/StereoFrame): rectified pair with its calibration
//   outputs: depth  (sensor_msgs/msg/Image, 32FC1 metres; NaN invalid, +Inf beyond max_depth_m)
#include <cmath>
#include <limits>
#include <optional>

#include "canopy/component.hpp"
#include "canopy/depth/learned_stereo.hpp"
#include "stereo_frame_view.hpp"

namespace canopy::depth {

class OnnxDepthComponent final : public Component {
 public:
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    LearnedStereoOptions o;
    o.model_path =
        ctx.param("model_path", "", "the ONNX model (input 1×2×H×W grey left/right, output 1×1×H×W)");
    o.input_width = ctx.param<int>("input.width", 640, "network input width [px]", Bounds::range(1, 8192));
    o.input_height = ctx.param<int>("input.height", 480, "network input height [px]", Bounds::range(1, 8192));
    o.scale = ctx.param("input.scale", 1.0 / 255.0, "pixel × scale …", Bounds::at_least(0));
    o.mean = ctx.param("input.mean", 0.0, "… − mean …");
    o.stddev = ctx.param("input.stddev", 1.0, "… / stddev", Bounds::at_least(0));
    o.output = ctx.param("output.kind", "disparity", "what the network returns",
                         Bounds::one_of({"disparity", "depth"}));
    o.output_scale = ctx.param("output.scale", 1.0, "multiplies the network's output", Bounds::at_least(0));
    max_depth_m_ =
        ctx.param("max_depth_m", 6.5, "farther depth becomes +Inf [m] (0: keep all)", Bounds::at_least(0));
    network_.emplace(o);  // throws with the reason: at configure time, not at the first frame
    out_ = ctx.publisher<sensor_msgs::msg::Image>("depth",
                                                  "depth in metres (32FC1), NaN invalid, +Inf beyond range");
    stride_ = FrameStride(ctx.param<int>("frame_stride", 1,
                                         "match every n-th frame (a depth stage slower than the camera)",
                                         Bounds::range(1, 1000)));
    ctx.subscribe<canopy_msgs::msg::StereoFrame>(
        "stereo", [this](const canopy_msgs::msg::StereoFrame& f) { on_frame(f); },
        SubscribeOptions{.queue_depth = 2, .description = "rectified stereo pair with calibration"});
  }

 private:
  void on_frame(const canopy_msgs::msg::StereoFrame& frame) {
    if (!stride_.take()) return;
    auto timer = ctx_->time_stage("depth");
    const StereoCalibration calibration = calibration_of(frame);
    std::vector<float> map = network_->infer(view_of(frame.left(), "left"), view_of(frame.right(), "right"));
    if (network_->options().output == "disparity") {
      map = depth_from_disparity(map, calibration.fx, calibration.baseline_m, max_depth_m_);
    } else if (max_depth_m_ > 0) {
      for (float& z : map)
        if (z > max_depth_m_) z = std::numeric_limits<float>::infinity();
    }
    out_.publish(depth_image(map, frame));
  }

  Context* ctx_ = nullptr;
  double max_depth_m_ = 6.5;
  std::optional<LearnedStereo> network_;
  FrameStride stride_;
  Publisher<sensor_msgs::msg::Image> out_;
};

}  // namespace canopy::depth

CANOPY_REGISTER_COMPONENT(canopy::depth::OnnxDepthComponent, "depth.onnx",
                          "Learned stereo depth from an ONNX model through OpenCV DNN");
