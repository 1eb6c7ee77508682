#include "canopy/rig/rigid_transform.hpp"

#include <stdexcept>

namespace canopy::rig {

Eigen::Isometry3d rigid_transform_from_rows(const std::vector<double>& rows, const std::string& parameter) {
  if (rows.size() != 16) {
    throw std::invalid_argument("parameter " + parameter +
                                " needs 16 numbers (a 4×4 matrix, row by row), got " +
                                std::to_string(rows.size()));
  }
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) m(r, c) = rows[static_cast<std::size_t>(4 * r + c)];
  }
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  if (!m.allFinite() || (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
      R.determinant() < 0 || (m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-12) {
    throw std::invalid_argument("parameter " + parameter +
                                " is not a rigid transform (a rotation, a translation, last row 0 0 0 1)");
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = m.topRightCorner<3, 1>();
  return T;
}

}  // namespace canopy::rig
