#include "canopy/sim/imu.hpp"

#include <cmath>
#include <stdexcept>

namespace canopy::sim {

bool ImuNoise::IsValid(std::string* error) const {
  if (gyro_noise_density < 0 || gyro_random_walk < 0 || accel_noise_density < 0 || accel_random_walk < 0 ||
      extra_gyro_noise_density < 0 || extra_accel_noise_density < 0) {
    if (error != nullptr) *error = "ImuNoise: every density must be >= 0";
    return false;
  }
  return true;
}

ImuModel::ImuModel(const ImuNoise& noise, double rate_hz, std::uint64_t seed)
    : noise_(noise), dt_(1.0 / rate_hz), rng_(seed) {
  std::string error;
  if (!noise.IsValid(&error)) throw std::invalid_argument(error);
  if (!(rate_hz > 0)) throw std::invalid_argument("ImuModel: rate_hz must be > 0");
}

Eigen::Vector3d ImuModel::gaussian() { return {normal_(rng_), normal_(rng_), normal_(rng_)}; }

ImuSample ImuModel::measure(const Eigen::Vector3d& true_rate, const Eigen::Vector3d& true_specific_force) {
  // Discrete white noise: σ_d = σ_c / √dt; bias random walk: Δb = σ_c·√dt·N(0, 1).
  const double root_dt = std::sqrt(dt_);
  const double gyro_sigma = std::hypot(noise_.gyro_noise_density, noise_.extra_gyro_noise_density) / root_dt;
  const double accel_sigma =
      std::hypot(noise_.accel_noise_density, noise_.extra_accel_noise_density) / root_dt;
  ImuSample sample{true_rate + gyro_bias_ + gyro_sigma * gaussian(),
                   true_specific_force + accel_bias_ + accel_sigma * gaussian()};
  gyro_bias_ += noise_.gyro_random_walk * root_dt * gaussian();
  accel_bias_ += noise_.accel_random_walk * root_dt * gaussian();
  return sample;
}

}  // namespace canopy::sim
