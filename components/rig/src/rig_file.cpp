#include "canopy/rig/rig_file.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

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

// A map node of the file, read key by key: every error names file:line:column and
// the dotted key; keys nobody read are reported as unknown.
class Section {
 public:
  Section(std::string file, YAML::Node node, std::string prefix)
      : file_(std::move(file)), node_(std::move(node)), prefix_(std::move(prefix)) {
    if (!node_.IsMap()) fail(node_, prefix_.empty() ? "the rig file" : prefix_, "must be a map of keys");
  }

  Section section(const std::string& key) { return Section(file_, required(key), dotted(key)); }

  double number(const std::string& key, double lo, double hi) {
    const YAML::Node n = required(key);
    double v = 0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, dotted(key), "must be a number");
    }
    if (!std::isfinite(v) || v < lo || v > hi) {
      std::ostringstream range;
      range << "must be in [" << lo << ", " << hi << "], got " << n.Scalar();
      fail(n, dotted(key), range.str());
    }
    return v;
  }

  int integer(const std::string& key, int lo, int hi) {
    const YAML::Node n = required(key);
    const double v = number(key, lo, hi);
    if (v != std::floor(v)) fail(n, dotted(key), "must be a whole number, got " + n.Scalar());
    return static_cast<int>(v);
  }

  std::string text(const std::string& key) {
    const YAML::Node n = required(key);
    if (!n.IsScalar()) fail(n, dotted(key), "must be text");
    return n.Scalar();
  }

  Eigen::Vector3d vector3(const std::string& key, double bound) {
    const YAML::Node n = required(key);
    if (!n.IsSequence() || n.size() != 3) fail(n, dotted(key), "must be a list of 3 numbers, like [0, 0, 0]");
    Eigen::Vector3d v;
    for (std::size_t i = 0; i < 3; ++i) {
      try {
        v[static_cast<Eigen::Index>(i)] = n[i].as<double>();
      } catch (const YAML::Exception&) {
        fail(n[i], dotted(key) + "[" + std::to_string(i) + "]", "must be a number");
      }
      if (!std::isfinite(v[static_cast<Eigen::Index>(i)]) ||
          std::abs(v[static_cast<Eigen::Index>(i)]) > bound) {
        std::ostringstream what;
        what << "must be finite and within ±" << bound;
        fail(n[i], dotted(key) + "[" + std::to_string(i) + "]", what.str());
      }
    }
    return v;
  }

  // Throws for the first key of this map that no reader asked for.
  void no_unknown_keys() const {
    for (const auto& entry : node_) {
      const std::string key = entry.first.Scalar();
      if (!read_.contains(key)) {
        std::string known;
        for (const auto& k : read_) known += (known.empty() ? "" : ", ") + k;
        fail(entry.first, dotted(key), "unknown key (valid here: " + known + ")");
      }
    }
  }

 private:
  YAML::Node required(const std::string& key) {
    read_.insert(key);
    const YAML::Node n = node_[key];
    if (!n.IsDefined() || n.IsNull()) fail(node_, dotted(key), "missing");
    return n;
  }

  std::string dotted(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }

  [[noreturn]] void fail(const YAML::Node& at, const std::string& key, const std::string& what) const {
    const YAML::Mark mark = at.Mark();
    throw std::runtime_error(file_ + ":" + std::to_string(mark.line + 1) + ":" +
                             std::to_string(mark.column + 1) + ": " + key + ": " + what);
  }

  std::string file_;
  YAML::Node node_;
  std::string prefix_;
  std::set<std::string> read_;
};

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
  if (!std::ifstream(path)) {
    throw std::runtime_error(path +
                             ": cannot open the rig file (rigs live in configs/rigs/, e.g. "
                             "configs/rigs/forest_stereo.yaml; relative paths start at the working "
                             "directory)");
  }
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) + ":" +
                             std::to_string(e.mark.column + 1) + ": not valid YAML: " + e.msg);
  }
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
