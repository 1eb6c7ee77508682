// Poses for the submapper's tests: level, at (x, y, z), heading `yaw` about W's z.
#pragma once

#include <Eigen/Geometry>

namespace canopy::submapper::test {

inline Eigen::Isometry3d pose(double x, double y, double z, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

}  // namespace canopy::submapper::test
