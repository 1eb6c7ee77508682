#include <opencv2/core.hpp>
#include <stdexcept>

#include "canopy/rig/euroc_calibration.hpp"

namespace canopy::rig {

namespace {

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  throw std::runtime_error(file + ": " + what);
}

std::vector<double> numbers(const cv::FileNode& node, const std::string& file, const std::string& key,
                            std::size_t count) {
  if (node.empty()) fail(file, "missing '" + key + "'");
  std::vector<double> values;
  if (node.isSeq()) {
    for (const auto& v : node) values.push_back(static_cast<double>(v));
  } else if (node.isReal() || node.isInt()) {
    values.push_back(static_cast<double>(node));
  }
  if (values.size() != count) {
    fail(file, "'" + key + "' must have " + std::to_string(count) + " numbers, has " +
                   std::to_string(values.size()));
  }
  return values;
}

Eigen::Isometry3d transform(const cv::FileStorage& fs, const std::string& file) {
  const auto d = numbers(fs["T_BS"]["data"], file, "T_BS.data", 16);
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) m(r, c) = d[static_cast<std::size_t>(r * 4 + c)];
  }
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-3 || R.determinant() < 0) {
    fail(file, "T_BS's rotation is not a rotation matrix");
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  // Re-orthonormalise the 10-digit rotation so that T and its inverse compose to identity.
  T.linear() = Eigen::Quaterniond(R).normalized().toRotationMatrix();
  T.translation() = m.topRightCorner<3, 1>();
  return T;
}

cv::FileStorage open(const std::string& file) {
  cv::FileStorage fs;
  try {
    fs.open(file, cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    fail(file, std::string("not a readable sensor.yaml: ") + e.what());
  }
  if (!fs.isOpened()) fail(file, "cannot open (is this an EuRoC mav0/ folder?)");
  return fs;
}

CameraCalibration camera(const std::string& file) {
  const cv::FileStorage fs = open(file);
  CameraCalibration c;
  const std::string model = fs["camera_model"].empty() ? "" : std::string(fs["camera_model"]);
  if (model != "pinhole") fail(file, "camera_model must be 'pinhole', is '" + model + "'");
  const std::string distortion = fs["distortion_model"].empty() ? "" : std::string(fs["distortion_model"]);
  if (distortion != "radial-tangential") {
    fail(file, "distortion_model must be 'radial-tangential', is '" + distortion + "'");
  }
  const auto resolution = numbers(fs["resolution"], file, "resolution", 2);
  c.width = static_cast<int>(resolution[0]);
  c.height = static_cast<int>(resolution[1]);
  const auto k = numbers(fs["intrinsics"], file, "intrinsics", 4);
  c.fx = k[0];
  c.fy = k[1];
  c.cx = k[2];
  c.cy = k[3];
  if (!(c.fx > 0 && c.fy > 0 && c.width > 0 && c.height > 0))
    fail(file, "intrinsics and resolution must be > 0");
  const auto d = numbers(fs["distortion_coefficients"], file, "distortion_coefficients", 4);
  std::copy(d.begin(), d.end(), c.distortion.begin());
  c.T_BS = transform(fs, file);
  c.rate_hz = numbers(fs["rate_hz"], file, "rate_hz", 1)[0];
  return c;
}

ImuCalibration imu(const std::string& file) {
  const cv::FileStorage fs = open(file);
  ImuCalibration c;
  c.T_BS = transform(fs, file);
  c.rate_hz = numbers(fs["rate_hz"], file, "rate_hz", 1)[0];
  c.gyro_noise_density = numbers(fs["gyroscope_noise_density"], file, "gyroscope_noise_density", 1)[0];
  c.gyro_random_walk = numbers(fs["gyroscope_random_walk"], file, "gyroscope_random_walk", 1)[0];
  c.accel_noise_density =
      numbers(fs["accelerometer_noise_density"], file, "accelerometer_noise_density", 1)[0];
  c.accel_random_walk = numbers(fs["accelerometer_random_walk"], file, "accelerometer_random_walk", 1)[0];
  for (const double v :
       {c.rate_hz, c.gyro_noise_density, c.gyro_random_walk, c.accel_noise_density, c.accel_random_walk}) {
    if (!(v > 0)) fail(file, "rate and noise parameters must be > 0");
  }
  return c;
}

}  // namespace

EurocCalibration read_euroc_calibration(const std::string& mav0_dir) {
  EurocCalibration c;
  c.cam0 = camera(mav0_dir + "/cam0/sensor.yaml");
  c.cam1 = camera(mav0_dir + "/cam1/sensor.yaml");
  c.imu = imu(mav0_dir + "/imu0/sensor.yaml");
  if (c.cam0.width != c.cam1.width || c.cam0.height != c.cam1.height) {
    throw std::runtime_error(mav0_dir + ": cam0 and cam1 have different resolutions");
  }
  return c;
}

}  // namespace canopy::rig
