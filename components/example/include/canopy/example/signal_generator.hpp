// A deterministic test signal: offset + amplitude·sin(2π·f·t) plus seeded Gaussian
// noise. The same options and seed give the same values on every machine.
#pragma once

#include <cstdint>
#include <random>
#include <string>

#include "canopy/fields.hpp"

namespace canopy::example {

struct SignalOptions {
  double amplitude = 1.0;     // >= 0
  double frequency_hz = 1.0;  // >= 0
  double offset = 0.0;
  double noise_stddev = 0.0;  // >= 0; 0 = no noise
  std::uint64_t seed = 1;

  bool IsValid(std::string* error) const;
  // Each field once: its parameter name, help and bounds (canopy/fields.hpp).
  template <class Visit>
  void visit_fields(Visit&& visit) {
    visit(field("amplitude", amplitude, "sine amplitude", Bounds::at_least(0)));
    visit(field("frequency_hz", frequency_hz, "sine frequency [Hz]", Bounds::at_least(0)));
    visit(field("offset", offset, "constant added to the signal"));
    visit(field("noise_stddev", noise_stddev, "Gaussian noise std-dev", Bounds::at_least(0)));
    visit(field("seed", seed, "noise seed", Bounds::at_least(0)));
  }
};

class SignalGenerator {
 public:
  explicit SignalGenerator(const SignalOptions& options);
  // The value at `t_seconds`; consumes one noise draw per call.
  double value_at(double t_seconds);

 private:
  SignalOptions options_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_;
};

}  // namespace canopy::example
