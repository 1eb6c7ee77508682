// IMU measurements in the body frame S: angular rate and specific force, with white
// noise and a bias random walk (continuous-time densities, as Kalibr and the EuRoC
// sensor.yaml state them), plus optional extra white noise the estimator does not
// know about (the paper's anchoring experiment). Defaults: EuRoC's ADIS16448.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <string>

namespace canopy::sim {

struct ImuNoise {
  double gyro_noise_density = 1.6968e-4;   // [rad/s/√Hz]
  double gyro_random_walk = 1.9393e-5;     // [rad/s²/√Hz]
  double accel_noise_density = 2.0e-3;     // [m/s²/√Hz]
  double accel_random_walk = 3.0e-3;       // [m/s³/√Hz]
  double extra_gyro_noise_density = 0.0;   // unmodelled, added on top [rad/s/√Hz]
  double extra_accel_noise_density = 0.0;  // unmodelled, added on top [m/s²/√Hz]
  bool IsValid(std::string* error) const;
};

struct ImuSample {
  Eigen::Vector3d angular_velocity;     // [rad/s] in S
  Eigen::Vector3d linear_acceleration;  // specific force [m/s²] in S (reads +g up at rest)
};

class ImuModel {
 public:
  ImuModel(const ImuNoise& noise, double rate_hz, std::uint64_t seed);
  // One sample of the true rate and specific force; advances the biases by 1/rate.
  ImuSample measure(const Eigen::Vector3d& true_rate, const Eigen::Vector3d& true_specific_force);
  const Eigen::Vector3d& gyro_bias() const { return gyro_bias_; }
  const Eigen::Vector3d& accel_bias() const { return accel_bias_; }

 private:
  Eigen::Vector3d gaussian();

  ImuNoise noise_;
  double dt_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Eigen::Vector3d gyro_bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_ = Eigen::Vector3d::Zero();
};

}  // namespace canopy::sim
