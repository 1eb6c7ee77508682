// Writes a stereo + IMU recording in EuRoC's ASL layout (mav0/cam0, cam1, imu0,
// state_groundtruth_estimate0, each with data.csv and sensor.yaml), so that any run can
// be replayed by dataset.euroc and fed to other VIO systems on exactly the same data.
// The images are already rectified: the cameras' sensor.yaml files say pinhole with zero
// distortion, cam0 at T_SC1 and cam1 the baseline along its x axis.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <fstream>
#include <string>

#include "canopy/dataset/euroc.hpp"

namespace canopy::dataset {

struct EurocRecording {
  rig::RectifiedStereo camera;  // intrinsics, baseline, T_SC1
  double camera_rate_hz = 15;
  rig::ImuCalibration imu;  // noise and rate (T_BS: S is the body frame, identity)
};

class EurocWriter {
 public:
  // Creates <directory>/mav0/...; throws std::runtime_error when it cannot.
  EurocWriter(const std::string& directory, const EurocRecording& recording);

  void write_frame(std::int64_t stamp_ns, const std::uint8_t* left, const std::uint8_t* right, int stride);
  void write_imu(std::int64_t stamp_ns, const Eigen::Vector3d& angular_velocity,
                 const Eigen::Vector3d& linear_acceleration);
  // Biases unknown to the recorder are written as nan.
  void write_ground_truth(std::int64_t stamp_ns, const Eigen::Isometry3d& T_WS, const Eigen::Vector3d& v_W);
  void flush();

  std::size_t frames() const { return frames_; }
  std::size_t imu_samples() const { return imu_samples_; }
  std::size_t ground_truth_states() const { return ground_truth_; }
  const std::string& mav0() const { return mav0_; }

 private:
  std::string mav0_;
  EurocRecording recording_;
  std::ofstream cam0_csv_, cam1_csv_, imu_csv_, truth_csv_;
  std::size_t frames_ = 0, imu_samples_ = 0, ground_truth_ = 0;
};

}  // namespace canopy::dataset
