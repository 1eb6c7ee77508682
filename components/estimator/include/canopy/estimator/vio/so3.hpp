// SO(3) exponential and logarithm maps and the right Jacobian (Forster et al. 2017,
// eq. 1–8), for the IMU preintegration and its error terms.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace canopy::estimator::vio {

Eigen::Matrix3d hat(const Eigen::Vector3d& w);
Eigen::Matrix3d exp_so3(const Eigen::Vector3d& phi);
Eigen::Vector3d log_so3(const Eigen::Matrix3d& R);
// Jr(φ): Exp(φ + δφ) ≈ Exp(φ) · Exp(Jr(φ) δφ).
Eigen::Matrix3d right_jacobian(const Eigen::Vector3d& phi);
// The heading of R's x axis about W's z (what a loop corrects besides position).
double yaw_of(const Eigen::Matrix3d& R);

}  // namespace canopy::estimator::vio
