// On-manifold IMU preintegration (Forster, Carlone, Dellaert, Scaramuzza: "On-Manifold
// Preintegration for Real-Time Visual-Inertial Odometry", T-RO 2017): the relative
// rotation, velocity and position between two states from the samples in between,
// independent of the states, with first-order corrections for bias changes and the
// covariance of the preintegrated noise.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "canopy/fields.hpp"

namespace canopy::estimator::vio {

// Continuous-time densities as Kalibr and EuRoC's sensor.yaml give them.
struct ImuNoiseParameters {
  double gyro_noise_density = 1.6968e-4;  // [rad/s/√Hz]
  double gyro_random_walk = 1.9393e-5;    // [rad/s²/√Hz]
  double accel_noise_density = 2.0e-3;    // [m/s²/√Hz]
  double accel_random_walk = 3.0e-3;      // [m/s³/√Hz]
  bool IsValid(std::string* error) const;
  template <class Visit>
  void visit_fields(Visit&& visit) {
    visit(field("gyro_noise_density", gyro_noise_density, "[rad/s/√Hz]", Bounds::range(1e-9, 1)));
    visit(field("gyro_random_walk", gyro_random_walk, "[rad/s²/√Hz]", Bounds::range(1e-12, 1)));
    visit(field("accel_noise_density", accel_noise_density, "[m/s²/√Hz]", Bounds::range(1e-9, 10)));
    visit(field("accel_random_walk", accel_random_walk, "[m/s³/√Hz]", Bounds::range(1e-12, 10)));
  }
};

struct ImuMeasurement {
  std::int64_t stamp_ns = 0;
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();     // [rad/s] in S
  Eigen::Vector3d linear_acceleration = Eigen::Vector3d::Zero();  // specific force [m/s²] in S
};

class ImuPreintegration {
 public:
  using Matrix9d = Eigen::Matrix<double, 9, 9>;

  // Biases at which the samples are integrated (the linearisation point).
  ImuPreintegration(const Eigen::Vector3d& gyro_bias, const Eigen::Vector3d& accel_bias,
                    const ImuNoiseParameters& noise);

  // Integrates one sample held constant over dt seconds.
  void integrate(const Eigen::Vector3d& angular_velocity, const Eigen::Vector3d& linear_acceleration,
                 double dt);

  double duration_s() const { return duration_s_; }
  const Eigen::Matrix3d& delta_R() const { return delta_R_; }
  const Eigen::Vector3d& delta_v() const { return delta_v_; }
  const Eigen::Vector3d& delta_p() const { return delta_p_; }
  const Eigen::Vector3d& gyro_bias() const { return gyro_bias_; }
  const Eigen::Vector3d& accel_bias() const { return accel_bias_; }

  // First-order corrections for biases b = b̄ + δb (Forster eq. 44).
  Eigen::Matrix3d corrected_delta_R(const Eigen::Vector3d& gyro_bias) const;
  Eigen::Vector3d corrected_delta_v(const Eigen::Vector3d& gyro_bias,
                                    const Eigen::Vector3d& accel_bias) const;
  Eigen::Vector3d corrected_delta_p(const Eigen::Vector3d& gyro_bias,
                                    const Eigen::Vector3d& accel_bias) const;

  const Eigen::Matrix3d& dR_dbg() const { return dR_dbg_; }
  const Eigen::Matrix3d& dv_dbg() const { return dv_dbg_; }
  const Eigen::Matrix3d& dv_dba() const { return dv_dba_; }
  const Eigen::Matrix3d& dp_dbg() const { return dp_dbg_; }
  const Eigen::Matrix3d& dp_dba() const { return dp_dba_; }
  // Covariance of the preintegrated noise, order [δφ, δv, δp].
  const Matrix9d& covariance() const { return covariance_; }
  const ImuNoiseParameters& noise() const { return noise_; }

 private:
  Eigen::Vector3d gyro_bias_, accel_bias_;
  ImuNoiseParameters noise_;
  double duration_s_ = 0;
  Eigen::Matrix3d delta_R_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d delta_v_ = Eigen::Vector3d::Zero(), delta_p_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d dR_dbg_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d dv_dbg_ = Eigen::Matrix3d::Zero(), dv_dba_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d dp_dbg_ = Eigen::Matrix3d::Zero(), dp_dba_ = Eigen::Matrix3d::Zero();
  Matrix9d covariance_ = Matrix9d::Zero();
};

// A state S of the vehicle: pose T_WS, velocity in W, biases.
struct NavState {
  Eigen::Matrix3d R_WS = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_WS = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
};

// The state at the end of the preintegrated interval starting at `start` (eq. 38), under
// gravity g_W, with the given biases (first-order corrected).
NavState predict(const NavState& start, const ImuPreintegration& pre, const Eigen::Vector3d& gravity_W,
                 const Eigen::Vector3d& gyro_bias, const Eigen::Vector3d& accel_bias);

}  // namespace canopy::estimator::vio
