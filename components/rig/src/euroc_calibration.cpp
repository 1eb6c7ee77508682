#include "canopy/rig/euroc_calibration.hpp"

#include <sstream>
#include <stdexcept>

#include "yaml_section.hpp"

namespace canopy::rig {

namespace {

// T_BS: a 4×4 row-major homogeneous transform whose rotation is a rotation matrix.
Eigen::Isometry3d transform(Section& s) {
  Section t = s.section("T_BS");
  t.integer("rows", 4, 4);
  t.integer("cols", 4, 4);
  const std::vector<double> d = t.numbers("data", 16);
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) m(r, c) = d[static_cast<std::size_t>(r * 4 + c)];
  }
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  const double off_orthonormal = (R.transpose() * R - Eigen::Matrix3d::Identity()).norm();
  if (off_orthonormal > 1e-3 || R.determinant() < 0) {
    std::ostringstream what;
    what << "the upper-left 3×3 block must be a rotation matrix (RᵀR = I, det R = +1), got |RᵀR − I| = "
         << off_orthonormal << ", det R = " << R.determinant();
    t.fail_at("data", what.str());
  }
  if (!m.bottomRows<1>().isApprox(Eigen::RowVector4d(0, 0, 0, 1), 1e-9))
    t.fail_at("data", "the last row must be 0, 0, 0, 1");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  // Re-orthonormalise the 10-digit rotation so that T and its inverse compose to identity.
  T.linear() = Eigen::Quaterniond(R).normalized().toRotationMatrix();
  T.translation() = m.topRightCorner<3, 1>();
  return T;
}

Section open(const std::string& file) {
  return Section(file, load_yaml(file, "cannot open (is this an EuRoC mav0/ folder?)"), "");
}

CameraCalibration camera(const std::string& file) {
  Section s = open(file);
  CameraCalibration c;
  if (const std::string model = s.text("camera_model"); model != "pinhole")
    s.fail_at("camera_model", "must be 'pinhole', got '" + model + "'");
  if (const std::string distortion = s.text("distortion_model"); distortion != "radial-tangential")
    s.fail_at("distortion_model", "must be 'radial-tangential', got '" + distortion + "'");
  const std::vector<double> resolution = s.numbers("resolution", 2);
  c.width = static_cast<int>(resolution[0]);
  c.height = static_cast<int>(resolution[1]);
  if (!(c.width > 0 && c.height > 0) || c.width != resolution[0] || c.height != resolution[1])
    s.fail_at("resolution", "must be two whole numbers > 0 (width, height)");
  const std::vector<double> k = s.numbers("intrinsics", 4);
  c.fx = k[0];
  c.fy = k[1];
  c.cx = k[2];
  c.cy = k[3];
  if (!(c.fx > 0 && c.fy > 0)) s.fail_at("intrinsics", "fu and fv (the first two) must be > 0");
  const std::vector<double> d = s.numbers("distortion_coefficients", 4);
  std::copy(d.begin(), d.end(), c.distortion.begin());
  c.T_BS = transform(s);
  c.rate_hz = s.number("rate_hz", 1e-3, 1e6);
  return c;
}

ImuCalibration imu(const std::string& file) {
  Section s = open(file);
  ImuCalibration c;
  c.T_BS = transform(s);
  c.rate_hz = s.number("rate_hz", 1e-3, 1e6);
  c.gyro_noise_density = s.number("gyroscope_noise_density", 1e-12, 10);
  c.gyro_random_walk = s.number("gyroscope_random_walk", 1e-12, 10);
  c.accel_noise_density = s.number("accelerometer_noise_density", 1e-12, 100);
  c.accel_random_walk = s.number("accelerometer_random_walk", 1e-12, 100);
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
