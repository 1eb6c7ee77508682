// Camera mounts given as parameters: a 4×4 rigid transform written row by row.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace canopy::rig {

// Throws std::invalid_argument naming `parameter` unless `rows` holds 16 finite numbers
// forming a rotation, a translation and the last row 0 0 0 1.
Eigen::Isometry3d rigid_transform_from_rows(const std::vector<double>& rows, const std::string& parameter);

}  // namespace canopy::rig
