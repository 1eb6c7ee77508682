// A deterministic test signal: offset + amplitude·sin(2π·f·t) plus seeded Gaussian
// noise. The same options and seed give the same values on every machine.
#pragma once

#include <cstdint>
#include <random>
#include <string>

namespace canopy::example {

struct SignalOptions {
  double amplitude = 1.0;     // >= 0
  double frequency_hz = 1.0;  // >= 0
  double offset = 0.0;
  double noise_stddev = 0.0;  // >= 0; 0 = no noise
  std::uint64_t seed = 1;

  bool IsValid(std::string* error) const;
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
