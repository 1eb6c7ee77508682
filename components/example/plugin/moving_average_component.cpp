// example.moving_average — smooths samples.
//   inputs:  in  (canopy_msgs/msg/ScalarStamped)
//   outputs: out (canopy_msgs/msg/ScalarStamped), same stamp, mean of the last `window` values
#include "canopy/component.hpp"
#include "canopy/example/moving_average.hpp"
#include "sample_message.hpp"

namespace canopy::example {

class MovingAverageComponent final : public Component {
 public:
  void configure(Context& ctx) override {
    window_ = static_cast<std::size_t>(
        ctx.param<std::int64_t>("window", 5, "number of samples averaged", Bounds::range(1, 100000)));
    out_ = ctx.publisher<SampleMessage>("out", "smoothed samples");
    ctx.subscribe<SampleMessage>(
        "in", [this](const SampleMessage& m) { on_sample(to_sample(m)); },
        SubscribeOptions{.queue_depth = 100, .description = "raw samples"});
  }

  void start() override { filter_.emplace(window_); }

 private:
  void on_sample(const Sample& sample) {
    out_.publish(to_message(Sample{sample.stamp_ns, filter_->add(sample.value)}));
  }

  std::size_t window_ = 5;
  std::optional<MovingAverage> filter_;
  Publisher<SampleMessage> out_;
};

}  // namespace canopy::example

CANOPY_REGISTER_COMPONENT(canopy::example::MovingAverageComponent, "example.moving_average",
                          "Moving average of samples over a window");
