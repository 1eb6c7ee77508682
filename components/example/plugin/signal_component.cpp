// example.signal — a seeded noisy sine wave.
//   outputs: out (canopy_msgs/msg/ScalarStamped) at rate_hz
// With `owns_clock: true` it drives the sim clock (one step per sample) and ends
// the run after duration_s; otherwise it publishes from a timer.
#include <stdexcept>

#include "canopy/component.hpp"
#include "canopy/example/signal_generator.hpp"
#include "sample_message.hpp"

namespace canopy::example {

class SignalComponent final : public Component {
 public:
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    ctx.params(options_);
    const double rate_hz = ctx.param("rate_hz", 100.0, "samples per second", Bounds::range(0.001, 1e6));
    duration_s_ =
        ctx.param("duration_s", 0.0, "clock owner only: end the run after this much sim time (0 = never)",
                  Bounds::at_least(0));
    period_ = period_of_rate(rate_hz);
    out_ = ctx.publisher<SampleMessage>("out", "the signal");
    if (ctx.owns_clock()) {
      ctx.drive_clock([this](Time now) { return step(now); });
    } else {
      ctx.timer("sample", period_, [this] { publish_at(ctx_->now()); });
    }
  }

  void start() override { generator_.emplace(options_); }

 private:
  Time step(Time now) {
    if (duration_s_ > 0 && now.seconds() >= duration_s_) {
      ctx_->request_stop("signal duration reached");
      return now + period_;
    }
    publish_at(now);
    return now + period_;
  }

  void publish_at(Time t) { out_.publish(to_message(Sample{t.ns, generator_->value_at(t.seconds())})); }

  Context* ctx_ = nullptr;
  SignalOptions options_;
  std::optional<SignalGenerator> generator_;
  Duration period_{};
  double duration_s_ = 0;
  Publisher<SampleMessage> out_;
};

}  // namespace canopy::example

CANOPY_REGISTER_COMPONENT(canopy::example::SignalComponent, "example.signal",
                          "Seeded noisy sine wave source; can own the sim clock");
