#include "canopy/rig/rig_file.hpp"

#include <cmath>

#include "yaml_section.hpp"

namespace canopy::rig {

Eigen::Isometry3d camera_mount(const Eigen::Vector3d& position_m, const Eigen::Vector3d& rpy_deg) {
  Eigen::Matrix3d optical;  // columns: C's x, y, z axes in S when looking along S's x
  optical << 0, 0, 1,       //
      -1, 0, 0,             //
      0, -1, 0;
  const Eigen::Vector3d rpy = rpy_deg * (M_PI / 180);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rpy.isZero() ? optical
                            : Eigen::Matrix3d(Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                                              Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                                              Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX())) *
                                  optical;
  T.translation() = position_m;
  return T;
}

namespace {

StereoCameraRig read_stereo(Section s) {
  StereoCameraRig c;
  c.width = s.integer("width", 16, 8192);
  c.height = s.integer("height", 16, 8192);
  c.focal_px = s.number("focal_px", 1, 1e5);
  c.baseline_m = s.number("baseline_m", 0.001, 10);
  c.rate_hz = s.number("rate_hz", 0.1, 1000);
  Section mount = s.section("mount");
  c.T_SC1 = camera_mount(mount.vector3("position_m", 100), mount.vector3("rpy_deg", 360));
  mount.no_unknown_keys();
  s.no_unknown_keys();
  return c;
}

ImuRig read_imu(Section s) {
  ImuRig imu;
  imu.rate_hz = s.number("rate_hz", 1, 100000);
  imu.gyro_noise_density = s.number("gyro_noise_density", 0, 1);
  imu.gyro_random_walk = s.number("gyro_random_walk", 0, 1);
  imu.accel_noise_density = s.number("accel_noise_density", 0, 10);
  imu.accel_random_walk = s.number("accel_random_walk", 0, 10);
  s.no_unknown_keys();
  return imu;
}

}  // namespace

Rig read_rig_file(const std::string& path) {
  const YAML::Node root = load_yaml(path,
                                    "cannot open the rig file (rigs live in configs/rigs/, e.g. "
                                    "configs/rigs/forest_stereo.yaml; relative paths start at the working "
                                    "directory)");
  Section top(path, root, "");
  Rig rig;
  rig.name = top.text("name");
  rig.stereo = read_stereo(top.section("stereo"));
  rig.imu = read_imu(top.section("imu"));
  Section body = top.section("body");
  rig.body_radius_m = body.number("radius_m", 0.01, 10);
  body.no_unknown_keys();
  top.no_unknown_keys();
  return rig;
}

}  // namespace canopy::rig
