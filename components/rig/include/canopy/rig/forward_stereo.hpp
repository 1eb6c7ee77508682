// The forward-looking stereo rig of the simulated vehicle: where its left camera sits in
// the body frame S (x forward, y left, z up).
#pragma once

#include <Eigen/Geometry>

namespace canopy::rig {

// Camera 1 (left) in S: optical axis along x, 10 cm ahead of the body centre.
Eigen::Isometry3d forward_stereo_T_SC1();

}  // namespace canopy::rig
