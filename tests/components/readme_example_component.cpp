// example.scale — multiplies each sample by a gain.
//   inputs:  in  (canopy_example/Sample)
//   outputs: out (canopy_example/Sample), same stamp, gain × value
#include "canopy/component.hpp"
#include "sample_message.hpp"  // canopy::example::Sample, topic type "canopy_example/Sample"

using canopy::example::Sample;

class Scale final : public canopy::Component {
 public:
  void configure(canopy::Context& ctx) override {
    gain_ = ctx.param("gain", 2.0, "output = gain * input", canopy::Bounds::range(-100, 100));
    out_ = ctx.publisher<Sample>("out", "scaled samples");
    ctx.subscribe<Sample>("in", [this](const Sample& s) {
      out_.publish(Sample{s.stamp_ns, gain_ * s.value});
    });
  }

 private:
  double gain_ = 2.0;
  canopy::Publisher<Sample> out_;
};

CANOPY_REGISTER_COMPONENT(Scale, "example.scale", "Multiplies samples by a gain");
