#include "canopy/estimator/vio/imu_preintegration.hpp"

#include <cmath>

#include "canopy/estimator/vio/so3.hpp"

namespace canopy::estimator::vio {

bool ImuNoiseParameters::IsValid(std::string* error) const {
  for (const double d : {gyro_noise_density, gyro_random_walk, accel_noise_density, accel_random_walk}) {
    if (!(d > 0 && std::isfinite(d))) {
      if (error) *error = "IMU noise densities and random walks must be finite and > 0";
      return false;
    }
  }
  return true;
}

ImuPreintegration::ImuPreintegration(const Eigen::Vector3d& gyro_bias, const Eigen::Vector3d& accel_bias,
                                     const ImuNoiseParameters& noise)
    : gyro_bias_(gyro_bias), accel_bias_(accel_bias), noise_(noise) {}

void ImuPreintegration::integrate(const Eigen::Vector3d& angular_velocity,
                                  const Eigen::Vector3d& linear_acceleration, double dt) {
  const Eigen::Vector3d w = angular_velocity - gyro_bias_;
  const Eigen::Vector3d a = linear_acceleration - accel_bias_;
  const Eigen::Matrix3d a_hat = hat(a);
  const Eigen::Vector3d phi = w * dt;
  const Eigen::Matrix3d dR = exp_so3(phi);
  const Eigen::Matrix3d Jr = right_jacobian(phi);
  const double dt2 = dt * dt;

  // Noise propagation (eq. 62–63), with the rotation before this step.
  Matrix9d A = Matrix9d::Identity();
  A.block<3, 3>(0, 0) = dR.transpose();
  A.block<3, 3>(3, 0) = -delta_R_ * a_hat * dt;
  A.block<3, 3>(6, 0) = -0.5 * delta_R_ * a_hat * dt2;
  A.block<3, 3>(6, 3) = Eigen::Matrix3d::Identity() * dt;
  Eigen::Matrix<double, 9, 6> B = Eigen::Matrix<double, 9, 6>::Zero();
  B.block<3, 3>(0, 0) = Jr * dt;
  B.block<3, 3>(3, 3) = delta_R_ * dt;
  B.block<3, 3>(6, 3) = 0.5 * delta_R_ * dt2;
  // Discrete-time white noise: σ_d² = σ_c² / dt.
  Eigen::Matrix<double, 6, 6> Q = Eigen::Matrix<double, 6, 6>::Zero();
  Q.diagonal().head<3>().setConstant(noise_.gyro_noise_density * noise_.gyro_noise_density / dt);
  Q.diagonal().tail<3>().setConstant(noise_.accel_noise_density * noise_.accel_noise_density / dt);
  covariance_ = A * covariance_ * A.transpose() + B * Q * B.transpose();

  // Bias Jacobians (appendix B), each from the previous step's values.
  dp_dba_ += dv_dba_ * dt - 0.5 * delta_R_ * dt2;
  dp_dbg_ += dv_dbg_ * dt - 0.5 * delta_R_ * a_hat * dR_dbg_ * dt2;
  dv_dba_ -= delta_R_ * dt;
  dv_dbg_ -= delta_R_ * a_hat * dR_dbg_ * dt;
  dR_dbg_ = dR.transpose() * dR_dbg_ - Jr * dt;

  delta_p_ += delta_v_ * dt + 0.5 * delta_R_ * a * dt2;
  delta_v_ += delta_R_ * a * dt;
  delta_R_ = delta_R_ * dR;
  // Keep ΔR a rotation despite rounding over many samples.
  const Eigen::Quaterniond q(delta_R_);
  delta_R_ = q.normalized().toRotationMatrix();
  duration_s_ += dt;
}

Eigen::Matrix3d ImuPreintegration::corrected_delta_R(const Eigen::Vector3d& gyro_bias) const {
  return delta_R_ * exp_so3(dR_dbg_ * (gyro_bias - gyro_bias_));
}

Eigen::Vector3d ImuPreintegration::corrected_delta_v(const Eigen::Vector3d& gyro_bias,
                                                     const Eigen::Vector3d& accel_bias) const {
  return delta_v_ + dv_dbg_ * (gyro_bias - gyro_bias_) + dv_dba_ * (accel_bias - accel_bias_);
}

Eigen::Vector3d ImuPreintegration::corrected_delta_p(const Eigen::Vector3d& gyro_bias,
                                                     const Eigen::Vector3d& accel_bias) const {
  return delta_p_ + dp_dbg_ * (gyro_bias - gyro_bias_) + dp_dba_ * (accel_bias - accel_bias_);
}

NavState predict(const NavState& start, const ImuPreintegration& pre, const Eigen::Vector3d& gravity_W,
                 const Eigen::Vector3d& gyro_bias, const Eigen::Vector3d& accel_bias) {
  const double t = pre.duration_s();
  NavState end;
  end.R_WS = start.R_WS * pre.corrected_delta_R(gyro_bias);
  end.v_W = start.v_W + gravity_W * t + start.R_WS * pre.corrected_delta_v(gyro_bias, accel_bias);
  end.p_WS = start.p_WS + start.v_W * t + 0.5 * gravity_W * t * t +
             start.R_WS * pre.corrected_delta_p(gyro_bias, accel_bias);
  return end;
}

}  // namespace canopy::estimator::vio
