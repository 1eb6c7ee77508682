#include "canopy/example/signal_generator.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace canopy::example {
namespace {

TEST(SignalOptions, DefaultsAreValid) {
  std::string error;
  EXPECT_TRUE(SignalOptions{}.IsValid(&error)) << error;
}

TEST(SignalOptions, ReportsViolatedConstraint) {
  SignalOptions options;
  options.noise_stddev = -1;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_EQ(error, "SignalOptions: noise_stddev must be >= 0, got -1");
  EXPECT_THROW(SignalGenerator{options}, std::invalid_argument);
}

// Without noise the signal is the analytic sine.
TEST(SignalGenerator, CleanSine) {
  SignalOptions options;
  options.amplitude = 2;
  options.frequency_hz = 0.25;
  options.offset = 1;
  SignalGenerator generator(options);
  EXPECT_NEAR(generator.value_at(1.0), 3.0, 1e-12);  // sin(pi/2)
  EXPECT_NEAR(generator.value_at(2.0), 1.0, 1e-12);
}

// The same seed gives the same noisy values; another seed does not.
TEST(SignalGenerator, SeededNoiseIsRepeatable) {
  SignalOptions options;
  options.noise_stddev = 0.5;
  SignalGenerator a(options), b(options);
  options.seed = 2;
  SignalGenerator c(options);
  double sum_sq = 0;
  bool differs = false;
  for (int i = 0; i < 2000; ++i) {
    const double t = i * 0.01;
    const double va = a.value_at(t);
    EXPECT_EQ(va, b.value_at(t));
    differs |= va != c.value_at(t);
    const double noise = va - std::sin(2 * 3.141592653589793 * t);
    sum_sq += noise * noise;
  }
  EXPECT_TRUE(differs);
  EXPECT_NEAR(std::sqrt(sum_sq / 2000), 0.5, 0.05);
}

}  // namespace
}  // namespace canopy::example
