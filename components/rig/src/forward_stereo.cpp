#include "canopy/rig/forward_stereo.hpp"

namespace canopy::rig {

Eigen::Isometry3d forward_stereo_T_SC1() {
  Eigen::Matrix3d R;  // columns: C's x, y, z axes in S
  R << 0, 0, 1,       //
      -1, 0, 0,       //
      0, -1, 0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = Eigen::Vector3d(0.10, 0.0475, 0.0);  // ahead of the body centre, left camera
  return T;
}

}  // namespace canopy::rig
