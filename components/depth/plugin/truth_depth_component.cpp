// depth.truth — the simulator's ground-truth depth as the depth estimate, with an
// optional error model (σ_z = k·z²) and range cut. A stand-in for depth.sgbm.
//   inputs:  truth (canopy_msgs/msg/DepthFrame, 32FC1 metres, e.g. /sim/depth)
//   outputs: depth (canopy_msgs/msg/DepthFrame, 32FC1 metres, NaN invalid), same stamp and
//            camera, its range the nearer of the truth's and max_depth_m
#include <cstring>

#include "canopy/component.hpp"
#include "canopy/depth/depth_model.hpp"
#include "canopy/msgs/canopy_msgs/DepthFrame.hpp"
#include "canopy/msgs/image_view.hpp"

namespace canopy::depth {

class TruthDepthComponent final : public Component {
 public:
  void configure(Context& ctx) override {
    options_.stddev_per_m2 =
        ctx.param("stddev_per_m2", 0.0, "depth noise σ = k·z² [1/m] (0 = exact)", Bounds::range(0, 1));
    options_.max_depth_m =
        ctx.param("max_depth_m", 0.0, "cut depth beyond this [m] (0 = keep all)", Bounds::at_least(0));
    seed_ = static_cast<std::uint64_t>(ctx.param<std::int64_t>("seed", 1, "noise seed", Bounds::at_least(0)));
    frame_stride_ =
        ctx.param<int>("frame_stride", 1, "publish every n-th frame (a depth network slower than the camera)",
                       Bounds::range(1, 1000));
    out_ = ctx.publisher<canopy_msgs::msg::DepthFrame>("depth", "depth in metres (32FC1)");
    ctx.subscribe<canopy_msgs::msg::DepthFrame>(
        "truth", [this](const canopy_msgs::msg::DepthFrame& frame) { on_depth(frame); },
        SubscribeOptions{.queue_depth = 2, .description = "ground-truth depth (32FC1)"});
  }

  void start() override { rng_.seed(seed_); }

 private:
  void on_depth(const canopy_msgs::msg::DepthFrame& frame) {
    const sensor_msgs::msg::Image& truth = frame.depth();
    const msgs::ImageView<float> view(truth, "32FC1");  // throws with the reason on a malformed image
    if (frames_++ % frame_stride_ != 0) return;
    canopy_msgs::msg::DepthFrame depth;
    depth.header(frame.header());
    depth.info(frame.info());
    const double cut = options_.max_depth_m, range = frame.max_range_m();
    depth.max_range_m(cut > 0 && (range == 0 || cut < range) ? cut : range);
    sensor_msgs::msg::Image& out = depth.depth();
    out.header(truth.header());
    out.width(view.width());
    out.height(view.height());
    out.encoding("32FC1");
    out.step(view.width() * 4);
    out.data().resize(static_cast<std::size_t>(view.width()) * view.height() * 4);
    auto* pixels = reinterpret_cast<float*>(out.data().data());
    for (std::uint32_t r = 0; r < view.height(); ++r) {
      std::memcpy(pixels + static_cast<std::size_t>(r) * view.width(), view.row(r).data(), view.width() * 4);
    }
    apply_depth_model({pixels, static_cast<std::size_t>(view.width()) * view.height()}, options_, rng_);
    out_.publish(std::move(depth));
  }

  DepthModelOptions options_;
  std::uint64_t seed_ = 1;
  int frame_stride_ = 1;
  std::uint64_t frames_ = 0;
  std::mt19937_64 rng_;
  Publisher<canopy_msgs::msg::DepthFrame> out_;
};

}  // namespace canopy::depth

CANOPY_REGISTER_COMPONENT(canopy::depth::TruthDepthComponent, "depth.truth",
                          "Ground-truth depth with an optional z² noise model and range cut");
