// example.scale — multiplies each sample by a gain.
//   inputs:  in  (canopy_msgs/msg/ScalarStamped)
//   outputs: out (canopy_msgs/msg/ScalarStamped), same stamp, gain × value
#include "canopy/component.hpp"
#include "canopy/msgs/canopy_msgs/ScalarStamped.hpp"  // the message and its MessageTraits

using canopy_msgs::msg::ScalarStamped;

class Scale final : public canopy::Component {
 public:
  void configure(canopy::Context& ctx) override {
    gain_ = ctx.param("gain", 2.0, "output = gain * input", canopy::Bounds::range(-100, 100));
    out_ = ctx.publisher<ScalarStamped>("out", "scaled samples");
    ctx.subscribe<ScalarStamped>("in", [this](const ScalarStamped& in) {
      ScalarStamped out = in;
      out.value(gain_ * in.value());
      out_.publish(std::move(out));
    });
  }

 private:
  double gain_ = 2.0;
  canopy::Publisher<ScalarStamped> out_;
};

CANOPY_REGISTER_COMPONENT(Scale, "example.scale", "Multiplies samples by a gain");
