#include "canopy/example/signal_generator.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace canopy::example {

bool SignalOptions::IsValid(std::string* error) const {
  if (!(amplitude >= 0)) return invalid(error, "SignalOptions: amplitude must be >= 0, got ", amplitude);
  if (!(frequency_hz >= 0))
    return invalid(error, "SignalOptions: frequency_hz must be >= 0, got ", frequency_hz);
  if (!(noise_stddev >= 0))
    return invalid(error, "SignalOptions: noise_stddev must be >= 0, got ", noise_stddev);
  if (!std::isfinite(offset)) return invalid(error, "SignalOptions: offset must be finite, got ", offset);
  return true;
}

SignalGenerator::SignalGenerator(const SignalOptions& options)
    : options_(options), rng_(options.seed), noise_(0.0, 1.0) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
}

double SignalGenerator::value_at(double t_seconds) {
  const double clean = options_.offset + options_.amplitude * std::sin(2.0 * std::numbers::pi *
                                                                       options_.frequency_hz * t_seconds);
  return options_.noise_stddev > 0 ? clean + options_.noise_stddev * noise_(rng_) : clean;
}

}  // namespace canopy::example
