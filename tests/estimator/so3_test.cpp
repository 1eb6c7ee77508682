#include "canopy/estimator/vio/so3.hpp"

#include <gtest/gtest.h>

namespace canopy::estimator::vio {
namespace {

TEST(So3, LogInvertsExp) {
  for (const Eigen::Vector3d& phi :
       {Eigen::Vector3d(0.1, -0.2, 0.3), Eigen::Vector3d(1e-10, 0, 0), Eigen::Vector3d(2.5, 0.5, -1.0)}) {
    EXPECT_LT((log_so3(exp_so3(phi)) - phi).norm(), 1e-9);
  }
}

TEST(So3, RightJacobianMatchesFiniteDifferences) {
  const Eigen::Vector3d phi(0.4, -0.7, 0.2);
  const double eps = 1e-7;
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::Vector3d d = Eigen::Vector3d::Unit(axis) * eps;
    const Eigen::Vector3d column = log_so3(exp_so3(phi).transpose() * exp_so3(phi + d)) / eps;
    EXPECT_LT((column - right_jacobian(phi).col(axis)).norm(), 1e-6);
  }
}

}  // namespace
}  // namespace canopy::estimator::vio
