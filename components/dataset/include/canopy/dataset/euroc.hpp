// EuRoC MAV datasets in their ASL layout (Burri et al., IJRR 2016): the stereo frames
// paired by timestamp, the IMU samples and the ground truth, with the rig's calibration
// (canopy/rig/euroc_calibration.hpp).
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "canopy/rig/euroc_calibration.hpp"

namespace canopy::dataset {

struct EurocFrame {
  std::int64_t stamp_ns = 0;
  std::string left_path, right_path;
};

struct EurocImuSample {
  std::int64_t stamp_ns = 0;
  Eigen::Vector3d angular_velocity, linear_acceleration;
};

// One ground-truth state: the body (IMU) pose in the ground truth's world frame.
struct EurocGroundTruth {
  std::int64_t stamp_ns = 0;
  Eigen::Vector3d position, velocity, gyro_bias, accel_bias;
  Eigen::Quaterniond orientation;
};

struct EurocSequence {
  rig::EurocCalibration calibration;
  std::vector<EurocFrame> frames;  // stamps present in both cameras, in time order
  int unpaired_frames = 0;         // stamps only one camera has
  std::vector<EurocImuSample> imu;
  std::vector<EurocGroundTruth> ground_truth;
};

// Reads mav0/; ground truth from `ground_truth_csv` when given, else from
// mav0/state_groundtruth_estimate0/data.csv when it exists (same columns: ns, p, q wxyz,
// v, b_w, b_a). Throws std::runtime_error naming file and line of anything malformed.
EurocSequence read_euroc(const std::string& mav0_dir, const std::string& ground_truth_csv = "");

// A mono8 image from a PNG file; throws when it is missing, unreadable or of another size.
std::vector<std::uint8_t> load_mono8(const std::string& path, int width, int height);

}  // namespace canopy::dataset
