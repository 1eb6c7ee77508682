// The sliding window's error terms: zero at consistent states, and their (automatic)
// Jacobians against central finite differences of the same residual.
#include "vio/cost_functions.hpp"

#include <ceres/numeric_diff_cost_function.h>
#include <gtest/gtest.h>

#include <random>

#include "canopy/estimator/vio/so3.hpp"

namespace canopy::estimator::vio {
namespace {

const Eigen::Vector3d kGravity(0, 0, -9.81);

using Pose = Eigen::Matrix<double, 7, 1>;
using SpeedBias = Eigen::Matrix<double, 9, 1>;

Pose pose(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  Pose x;
  x.head<3>() = p;
  x.tail<4>() = Eigen::Quaterniond(R).coeffs();
  return x;
}

ImuPreintegration some_preintegration(const Eigen::Vector3d& bg, const Eigen::Vector3d& ba) {
  ImuPreintegration pre(bg, ba, ImuNoiseParameters{});
  for (int k = 0; k < 40; ++k) {
    pre.integrate(Eigen::Vector3d(0.2, -0.1, 0.3 + 0.01 * k), Eigen::Vector3d(0.5, -0.3 * k * 0.05, 9.9),
                  0.005);
  }
  return pre;
}

// Compares the Jacobians of two cost functions (automatic and numeric) at the same point.
void expect_same_jacobians(const ceres::CostFunction& automatic, const ceres::CostFunction& numeric,
                           const std::vector<const double*>& parameters, double tolerance) {
  const int residuals = automatic.num_residuals();
  const auto& sizes = automatic.parameter_block_sizes();
  std::vector<std::vector<double>> ja(sizes.size()), jn(sizes.size());
  std::vector<double*> pa, pn;
  for (std::size_t b = 0; b < sizes.size(); ++b) {
    ja[b].resize(residuals * sizes[b]);
    jn[b].resize(residuals * sizes[b]);
    pa.push_back(ja[b].data());
    pn.push_back(jn[b].data());
  }
  std::vector<double> ra(residuals), rn(residuals);
  ASSERT_TRUE(automatic.Evaluate(parameters.data(), ra.data(), pa.data()));
  ASSERT_TRUE(numeric.Evaluate(parameters.data(), rn.data(), pn.data()));
  for (std::size_t b = 0; b < sizes.size(); ++b) {
    for (std::size_t k = 0; k < ja[b].size(); ++k) {
      EXPECT_NEAR(ja[b][k], jn[b][k], tolerance * (1 + std::abs(jn[b][k])))
          << "block " << b << " entry " << k;
    }
  }
}

TEST(ImuError, IsZeroAtThePredictedState) {
  const Eigen::Vector3d bg(0.01, 0.0, -0.01), ba(0.05, -0.02, 0.1);
  const auto pre = some_preintegration(bg, ba);
  const NavState start{exp_so3(Eigen::Vector3d(0.1, 0.2, -0.3)), Eigen::Vector3d(1, 2, 3),
                       Eigen::Vector3d(0.5, 0, -0.2)};
  const NavState end = predict(start, pre, kGravity, bg, ba);
  const Pose xi = pose(start.R_WS, start.p_WS), xj = pose(end.R_WS, end.p_WS);
  SpeedBias si, sj;
  si << start.v_W, bg, ba;
  sj << end.v_W, bg, ba;
  std::unique_ptr<ceres::CostFunction> cost(ImuError::Create(pre, kGravity));
  const double* parameters[] = {xi.data(), si.data(), xj.data(), sj.data()};
  Eigen::Matrix<double, 15, 1> r;
  ASSERT_TRUE(cost->Evaluate(parameters, r.data(), nullptr));
  EXPECT_LT(r.norm(), 1e-6);
  // A position error shows in the position rows only, weighted by the information.
  Pose moved = xj;
  moved(0) += 0.01;
  const double* moved_parameters[] = {xi.data(), si.data(), moved.data(), sj.data()};
  ASSERT_TRUE(cost->Evaluate(moved_parameters, r.data(), nullptr));
  EXPECT_GT(r.norm(), 1.0);
}

TEST(ImuError, JacobiansMatchFiniteDifferences) {
  const Eigen::Vector3d bg(0.01, 0.0, -0.01), ba(0.05, -0.02, 0.1);
  const auto pre = some_preintegration(bg, ba);
  const Pose xi = pose(exp_so3(Eigen::Vector3d(0.1, 0.2, -0.3)), Eigen::Vector3d(1, 2, 3));
  const Pose xj = pose(exp_so3(Eigen::Vector3d(0.15, 0.25, -0.2)), Eigen::Vector3d(1.1, 2.0, 2.9));
  SpeedBias si, sj;
  si << 0.5, 0.1, -0.2, bg + Eigen::Vector3d(1e-3, 0, 0), ba + Eigen::Vector3d(0, 0.01, 0);
  sj << 0.6, 0.0, -0.1, bg, ba;
  std::unique_ptr<ceres::CostFunction> automatic(ImuError::Create(pre, kGravity));
  ceres::NumericDiffOptions options;
  std::unique_ptr<ceres::CostFunction> numeric(
      new ceres::NumericDiffCostFunction<ImuError, ceres::CENTRAL, 15, 7, 9, 7, 9>(
          new ImuError(pre, kGravity), ceres::TAKE_OWNERSHIP, 15, options));
  expect_same_jacobians(*automatic, *numeric, {xi.data(), si.data(), xj.data(), sj.data()}, 1e-5);
}

TEST(ReprojectionError, IsZeroForTheTrueProjectionAndMatchesFiniteDifferences) {
  Eigen::Isometry3d T_SC = Eigen::Isometry3d::Identity();
  T_SC.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // camera looks along body x
  T_SC.translation() = Eigen::Vector3d(0.1, 0.05, 0);
  const Eigen::Matrix3d R_WS = exp_so3(Eigen::Vector3d(0.05, -0.1, 0.4));
  const Eigen::Vector3d p_WS(1, 2, 1.5);
  const Eigen::Vector3d point_C(0.3, -0.2, 4.0);
  const Eigen::Vector3d point_W = R_WS * (T_SC * point_C) + p_WS;
  const double fx = 380, fy = 381, cx = 320, cy = 240;
  const Eigen::Vector2d uv(fx * point_C.x() / point_C.z() + cx, fy * point_C.y() / point_C.z() + cy);
  const Pose x = pose(R_WS, p_WS);
  std::unique_ptr<ceres::CostFunction> cost(ReprojectionError::Create(uv, fx, fy, cx, cy, T_SC, 1.0));
  const double* parameters[] = {x.data(), point_W.data()};
  Eigen::Vector2d r;
  ASSERT_TRUE(cost->Evaluate(parameters, r.data(), nullptr));
  EXPECT_LT(r.norm(), 1e-9);

  const Eigen::Vector2d off = uv + Eigen::Vector2d(1.5, -0.5);
  std::unique_ptr<ceres::CostFunction> automatic(ReprojectionError::Create(off, fx, fy, cx, cy, T_SC, 1.0));
  std::unique_ptr<ceres::CostFunction> numeric(
      new ceres::NumericDiffCostFunction<ReprojectionError, ceres::CENTRAL, 2, 7, 3>(
          new ReprojectionError(off, fx, fy, cx, cy, T_SC, 1.0)));
  expect_same_jacobians(*automatic, *numeric, {x.data(), point_W.data()}, 1e-5);
}

// The pose-graph edge's error: its squared norm is rᵀ I r of the edge's own error r,
// zero at the measured relative pose; automatic Jacobians as finite differences.
TEST(RelativePoseError, WeighsTheEdgesErrorByItsInformationAndMatchesFiniteDifferences) {
  slam::RelativePoseEdge edge;
  edge.T_AB.linear() = exp_so3(Eigen::Vector3d(0.02, -0.05, 0.3));
  edge.T_AB.translation() = Eigen::Vector3d(0.6, -0.2, 0.05);
  Eigen::Matrix<double, 6, 6> a = Eigen::Matrix<double, 6, 6>::Random();
  edge.information = a * a.transpose() + Eigen::Matrix<double, 6, 6>::Identity();
  Eigen::Isometry3d T_WA = Eigen::Isometry3d::Identity();
  T_WA.linear() = exp_so3(Eigen::Vector3d(0.1, 0.05, -1.2));
  T_WA.translation() = Eigen::Vector3d(3, -1, 1.5);
  const Eigen::Isometry3d T_WB = T_WA * edge.T_AB;
  const Pose a_pose = pose(T_WA.linear(), T_WA.translation());
  Eigen::Isometry3d T_WB_off = T_WB;
  T_WB_off.translation() += Eigen::Vector3d(0.03, -0.02, 0.01);
  T_WB_off.linear() = T_WB.linear() * exp_so3(Eigen::Vector3d(0.01, 0.02, -0.015));
  std::unique_ptr<ceres::CostFunction> cost(RelativePoseError::Create(edge));
  Eigen::Matrix<double, 6, 1> r;
  for (const Eigen::Isometry3d& T : {T_WB, T_WB_off}) {
    const Pose b_pose = pose(T.linear(), T.translation());
    const double* parameters[] = {a_pose.data(), b_pose.data()};
    ASSERT_TRUE(cost->Evaluate(parameters, r.data(), nullptr));
    const Eigen::Matrix<double, 6, 1> e = slam::relative_pose_error(edge, T_WA.inverse() * T);
    EXPECT_NEAR(r.squaredNorm(), e.dot(edge.information * e), 1e-9 * (1 + e.squaredNorm()));
  }
  EXPECT_GT(r.norm(), 0.01);
  const Pose b_off = pose(T_WB_off.linear(), T_WB_off.translation());
  std::unique_ptr<ceres::CostFunction> numeric(
      new ceres::NumericDiffCostFunction<RelativePoseError, ceres::CENTRAL, 6, 7, 7>(
          new RelativePoseError(edge)));
  expect_same_jacobians(*cost, *numeric, {a_pose.data(), b_off.data()}, 1e-5);
}

}  // namespace
}  // namespace canopy::estimator::vio
