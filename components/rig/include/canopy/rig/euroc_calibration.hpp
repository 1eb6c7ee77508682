// A calibrated stereo rig as EuRoC MAV datasets describe it (Burri et al., IJRR 2016):
// reading `sensor.yaml` (intrinsics, radial-tangential distortion, T_BS, IMU noise), and
// the stereo rectification that turns the raw pair into the rectified pinhole pair
// Canopy's `/cam/stereo` carries, with the rectified camera's pose in the IMU frame S.
// Shared by the dataset player, the EuRoC recorder and the estimators.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <memory>
#include <string>

namespace canopy::rig {

struct CameraCalibration {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::array<double, 4> distortion{};                      // k1 k2 p1 p2 (radial-tangential)
  Eigen::Isometry3d T_BS = Eigen::Isometry3d::Identity();  // camera in the body frame
  double rate_hz = 0;
};

struct ImuCalibration {
  Eigen::Isometry3d T_BS = Eigen::Isometry3d::Identity();
  double rate_hz = 0;
  double gyro_noise_density = 0, gyro_random_walk = 0, accel_noise_density = 0, accel_random_walk = 0;
};

struct EurocCalibration {
  CameraCalibration cam0, cam1;  // left, right
  ImuCalibration imu;
};

// Throws std::runtime_error naming file:line:column and the key that is missing or
// malformed (the files are read with yaml-cpp; EuRoC's "%YAML:1.0" line is ignored).
EurocCalibration read_euroc_calibration(const std::string& mav0_dir);

// The rectified pair: camera 2 sits baseline_m along camera 1's x axis; T_SC1 is the
// rectified camera 1 (cam0 rotated by the rectification) in the IMU frame S.
struct RectifiedStereo {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0, baseline_m = 0;
  Eigen::Isometry3d T_SC1 = Eigen::Isometry3d::Identity();
};

// The rectified pair of a calibration, without building the image maps.
RectifiedStereo rectified_stereo(const EurocCalibration& calibration);

class StereoRectifier {
 public:
  explicit StereoRectifier(const EurocCalibration& calibration);
  ~StereoRectifier();
  StereoRectifier(const StereoRectifier&) = delete;
  StereoRectifier& operator=(const StereoRectifier&) = delete;

  const RectifiedStereo& rectified() const { return rectified_; }
  // Raw mono8 images of the calibration's size in, rectified mono8 of the same size out.
  void rectify(const std::uint8_t* raw_left, const std::uint8_t* raw_right, std::uint8_t* left,
               std::uint8_t* right) const;

 private:
  struct Maps;
  RectifiedStereo rectified_;
  std::unique_ptr<Maps> maps_;
};

}  // namespace canopy::rig
