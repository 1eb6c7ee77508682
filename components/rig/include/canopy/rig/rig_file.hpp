// The vehicle's sensor rig, declared once in a rig file (configs/rigs/*.yaml): the
// stereo camera (intrinsics, resolution, baseline, rate, mount in the body frame S), the
// IMU (rate, noise densities) and the body's collision radius. The simulator renders
// and publishes the rig it reads; every other component takes the camera from the
// messages (CameraInfo with each image, the mounts on /tf_static).
#pragma once

#include <Eigen/Geometry>
#include <string>

namespace canopy::rig {

struct StereoCameraRig {
  int width = 0, height = 0;  // [px]
  double focal_px = 0;        // fx = fy; the principal point is the image centre
  double baseline_m = 0;      // camera 2 sits this far along camera 1's x axis
  double rate_hz = 0;
  Eigen::Isometry3d T_SC1 = Eigen::Isometry3d::Identity();  // camera 1 (left) in S
};

struct ImuRig {
  double rate_hz = 0;
  double gyro_noise_density = 0;   // [rad/s/√Hz]
  double gyro_random_walk = 0;     // [rad/s²/√Hz]
  double accel_noise_density = 0;  // [m/s²/√Hz]
  double accel_random_walk = 0;    // [m/s³/√Hz]
};

struct Rig {
  std::string name;
  StereoCameraRig stereo;
  ImuRig imu;  // at the origin of S, axes of S
  double body_radius_m = 0;
};

// A camera mount from its position in S and its roll, pitch, yaw [deg] about S's
// x, y, z (applied yaw·pitch·roll, ROS's convention: pitch > 0 looks down). At zero
// angles the optical axis (C's z) is S's x, image x is −y and image y is −z.
Eigen::Isometry3d camera_mount(const Eigen::Vector3d& position_m, const Eigen::Vector3d& rpy_deg);

// Reads a rig file; throws std::runtime_error "FILE:LINE:COLUMN: KEY: what is wrong
// (what would be valid)" for a missing file, malformed YAML, a missing, unknown or
// out-of-range key.
Rig read_rig_file(const std::string& path);

}  // namespace canopy::rig
