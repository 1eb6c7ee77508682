// What both stereo depth adapters share: parameters max_depth_m and frame_stride, the
// input `stereo` and the output `depth`, and the "depth" stage timer. A subclass
// declares its method's parameters and turns a frame into depth.
#pragma once

#include <vector>

#include "canopy/component.hpp"
#include "canopy/msgs/canopy_msgs/DepthFrame.hpp"
#include "canopy/msgs/canopy_msgs/StereoFrame.hpp"
#include "stereo_frame_view.hpp"

namespace canopy::depth {

class StereoDepthComponent : public Component {
 public:
  void configure(Context& ctx) final {
    ctx_ = &ctx;
    configure_method(ctx);
    max_depth_m_ =
        ctx.param("max_depth_m", 6.5, "farther depth becomes +Inf [m] (0: keep all)", Bounds::at_least(0));
    stride_ =
        ctx.param<int>("frame_stride", 1, "match every n-th frame (a depth stage slower than the camera)",
                       Bounds::range(1, 1000));
    out_ = ctx.publisher<canopy_msgs::msg::DepthFrame>(
        "depth", "depth in metres (32FC1) of the left camera, NaN invalid, +Inf beyond range");
    ctx.subscribe<canopy_msgs::msg::StereoFrame>(
        "stereo", [this](const canopy_msgs::msg::StereoFrame& f) { on_frame(f); },
        SubscribeOptions{.queue_depth = 2, .description = "rectified stereo pair with calibration"});
  }

 protected:
  // Declares the method's own parameters (before the shared ones); throws when they are invalid.
  virtual void configure_method(Context& ctx) = 0;
  // Depth of the left camera in metres (REP 117: NaN invalid, +Inf beyond max_depth_m when > 0).
  virtual std::vector<float> depth_of(const canopy_msgs::msg::StereoFrame& frame,
                                      const StereoCalibration& calibration, double max_depth_m) = 0;

 private:
  void on_frame(const canopy_msgs::msg::StereoFrame& frame) {
    if (frames_++ % static_cast<unsigned long long>(stride_) != 0) return;
    auto timer = ctx_->time_stage("depth");
    out_.publish(depth_frame(depth_of(frame, calibration_of(frame), max_depth_m_), frame, max_depth_m_));
  }

  Context* ctx_ = nullptr;
  double max_depth_m_ = 6.5;
  int stride_ = 1;
  unsigned long long frames_ = 0;
  Publisher<canopy_msgs::msg::DepthFrame> out_;
};

}  // namespace canopy::depth
