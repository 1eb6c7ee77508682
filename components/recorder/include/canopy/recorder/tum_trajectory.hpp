// Trajectories in the TUM RGB-D format: one "t x y z qx qy qz qw" line per pose
// (seconds, metres, unit quaternion q_WS), the format evo and canopy-eval read.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace canopy::recorder {

struct PoseSample {
  double t = 0;  // [s]
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

// Nanosecond timestamps and micrometre positions: exact enough, and the same bytes
// for the same run.
std::string tum_line(const PoseSample& sample);
// Throws std::runtime_error naming the file when it cannot be written.
void write_tum(const std::string& path, const std::vector<PoseSample>& samples);

}  // namespace canopy::recorder
