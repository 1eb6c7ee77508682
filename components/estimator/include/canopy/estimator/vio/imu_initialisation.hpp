// The first state from the IMU samples before the first frame: at rest, gravity's
// direction in S from the mean specific force and the gyroscope bias from the mean rate,
// as good as the mean of that many samples (static); moving, the attitude from the mean
// specific force only and the biases left to the estimator's initial prior (moving:
// velocity comes from IMU and stereo in the first windows).
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "canopy/estimator/vio/imu_preintegration.hpp"

namespace canopy::estimator::vio {

struct InitialisationOptions {
  double window_s = 0.5;  // IMU samples before the first frame to use
  int min_samples = 10;
  double static_gyro_std = 0.02;  // [rad/s]: above, the vehicle is moving
  double static_accel_std = 0.3;  // [m/s²]
  bool IsValid(std::string* error) const;
};

struct InitialState {
  bool ok = false;
  bool static_start = false;
  std::string reason;                                  // why it failed
  Eigen::Matrix3d R_WS = Eigen::Matrix3d::Identity();  // yaw 0: W's x is the initial heading
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();
  // Static start: the standard error of the mean rate per axis (sample spread / √n).
  Eigen::Vector3d gyro_bias_standard_error = Eigen::Vector3d::Zero();
};

// Samples with stamps in [frame_ns − window, frame_ns].
InitialState initialise_from_imu(const std::vector<ImuMeasurement>& samples, std::int64_t frame_ns,
                                 const InitialisationOptions& options);

}  // namespace canopy::estimator::vio
