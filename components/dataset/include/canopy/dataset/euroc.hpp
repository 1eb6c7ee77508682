// EuRoC MAV datasets in their ASL layout (Burri et al., IJRR 2016): reading the
// calibration (`sensor.yaml`: intrinsics, radial-tangential distortion, T_BS, IMU noise),
// the stereo frames paired by timestamp, the IMU samples and the ground truth; and the
// stereo rectification that turns the raw pair into the rectified pinhole pair Canopy's
// `/cam/stereo` carries, with the rectified camera's pose in the IMU frame S.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace canopy::dataset {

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

// Throws std::runtime_error naming the file and the key that is missing or malformed.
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
  EurocCalibration calibration;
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
