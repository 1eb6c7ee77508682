#include "canopy/estimator/vio/imu_initialisation.hpp"

#include <cmath>

#include "canopy/fields.hpp"

namespace canopy::estimator::vio {

bool InitialisationOptions::IsValid(std::string* error) const {
  const auto fail = [error](const auto&... parts) { return invalid(error, parts...); };
  if (!(window_s > 0)) return fail("initialisation window_s must be > 0, got ", window_s);
  if (min_samples < 2) return fail("initialisation needs min_samples >= 2 IMU samples, got ", min_samples);
  if (!(static_gyro_std > 0 && static_accel_std > 0))
    return fail("static thresholds must be > 0, got ", static_gyro_std, " and ", static_accel_std);
  return true;
}

InitialState initialise_from_imu(const std::vector<ImuMeasurement>& samples, std::int64_t frame_ns,
                                 const InitialisationOptions& options) {
  InitialState state;
  const auto start_ns = frame_ns - static_cast<std::int64_t>(options.window_s * 1e9);
  Eigen::Vector3d gyro_sum = Eigen::Vector3d::Zero(), accel_sum = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_sq = Eigen::Vector3d::Zero(), accel_sq = Eigen::Vector3d::Zero();
  int n = 0;
  for (const auto& s : samples) {
    if (s.stamp_ns < start_ns || s.stamp_ns > frame_ns) continue;
    gyro_sum += s.angular_velocity;
    accel_sum += s.linear_acceleration;
    gyro_sq += s.angular_velocity.cwiseAbs2();
    accel_sq += s.linear_acceleration.cwiseAbs2();
    ++n;
  }
  if (n < options.min_samples) {
    state.reason = "waiting for IMU samples before the first frame (" + std::to_string(n) + " of " +
                   std::to_string(options.min_samples) + ")";
    return state;
  }
  const Eigen::Vector3d gyro_mean = gyro_sum / n, accel_mean = accel_sum / n;
  const double gyro_std = std::sqrt(std::max(0.0, (gyro_sq / n - gyro_mean.cwiseAbs2()).sum()));
  const double accel_std = std::sqrt(std::max(0.0, (accel_sq / n - accel_mean.cwiseAbs2()).sum()));
  if (accel_mean.norm() < 1.0) {
    state.reason = "mean specific force below 1 m/s² (free fall?): no gravity direction";
    return state;
  }
  state.ok = true;
  state.static_start = gyro_std < options.static_gyro_std && accel_std < options.static_accel_std;
  // At rest the accelerometer reads +g along W's z, seen in S: roll and pitch rotate it
  // onto z; yaw (unobservable) is 0, so W's x is the body's initial heading.
  const Eigen::Vector3d a = accel_mean.normalized();
  const double roll = std::atan2(a.y(), a.z()), pitch = std::atan2(-a.x(), std::hypot(a.y(), a.z()));
  state.R_WS =
      (Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  if (state.static_start) {
    state.gyro_bias = gyro_mean;
    const Eigen::Vector3d variance = (gyro_sq / n - gyro_mean.cwiseAbs2()).cwiseMax(0.0);
    state.gyro_bias_standard_error = (variance / (n - 1.0)).cwiseSqrt();
  }
  return state;
}

}  // namespace canopy::estimator::vio
