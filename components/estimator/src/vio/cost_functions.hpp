// Ceres error terms of the sliding window (private to the estimator core: Ceres headers
// stay in its few translation units). Parameter blocks:
//   pose       [7]: p_WS (x y z), q_WS (x y z w, Eigen order), manifold R³ × SO(3)
//   speed_bias [9]: v_W, gyroscope bias b_g, accelerometer bias b_a
//   point      [3]: landmark in W
#pragma once

#include <ceres/autodiff_cost_function.h>
#include <ceres/rotation.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "canopy/estimator/slam/relative_pose_edge.hpp"
#include "canopy/estimator/vio/imu_preintegration.hpp"

namespace canopy::estimator::vio {

template <typename T>
Eigen::Matrix<T, 3, 3> exp_so3_t(const Eigen::Matrix<T, 3, 1>& phi) {
  Eigen::Matrix<T, 3, 3> R;
  ceres::AngleAxisToRotationMatrix(phi.data(), R.data());  // column-major, as Eigen
  return R;
}

template <typename T>
Eigen::Matrix<T, 3, 1> log_so3_t(const Eigen::Matrix<T, 3, 3>& R) {
  Eigen::Matrix<T, 3, 1> phi;
  ceres::RotationMatrixToAngleAxis(R.data(), phi.data());
  return phi;
}

// Forster et al. 2017, eq. 45, plus the bias random walk between the two states; weighted
// by the square root of the information of the preintegrated noise and random walk.
class ImuError {
 public:
  static constexpr int kResiduals = 15;

  ImuError(const ImuPreintegration& pre, const Eigen::Vector3d& gravity_W)
      : pre_(pre), gravity_W_(gravity_W) {
    Eigen::Matrix<double, 15, 15> covariance = Eigen::Matrix<double, 15, 15>::Zero();
    covariance.topLeftCorner<9, 9>() = pre.covariance();
    const double t = std::max(pre.duration_s(), 1e-6);
    const auto& n = pre.noise();
    covariance.block<3, 3>(9, 9) = Eigen::Matrix3d::Identity() * n.gyro_random_walk * n.gyro_random_walk * t;
    covariance.block<3, 3>(12, 12) =
        Eigen::Matrix3d::Identity() * n.accel_random_walk * n.accel_random_walk * t;
    // Information = L Lᵀ; weighting the residual by Lᵀ gives ‖Lᵀ r‖² = rᵀ Σ⁻¹ r.
    const Eigen::Matrix<double, 15, 15> information = covariance.inverse();
    sqrt_information_ =
        Eigen::LLT<Eigen::Matrix<double, 15, 15>>(0.5 * (information + information.transpose()))
            .matrixL()
            .transpose();
  }

  template <typename T>
  bool operator()(const T* pose_i, const T* speed_bias_i, const T* pose_j, const T* speed_bias_j,
                  T* residual) const {
    using Vec3 = Eigen::Matrix<T, 3, 1>;
    using Mat3 = Eigen::Matrix<T, 3, 3>;
    const Eigen::Map<const Vec3> p_i(pose_i), p_j(pose_j);
    const Eigen::Map<const Eigen::Quaternion<T>> q_i(pose_i + 3), q_j(pose_j + 3);
    const Eigen::Map<const Vec3> v_i(speed_bias_i), bg_i(speed_bias_i + 3), ba_i(speed_bias_i + 6);
    const Eigen::Map<const Vec3> v_j(speed_bias_j), bg_j(speed_bias_j + 3), ba_j(speed_bias_j + 6);

    const Vec3 dbg = bg_i - pre_.gyro_bias().cast<T>();
    const Vec3 dba = ba_i - pre_.accel_bias().cast<T>();
    const Mat3 delta_R = pre_.delta_R().cast<T>() * exp_so3_t<T>(pre_.dR_dbg().cast<T>() * dbg);
    const Vec3 delta_v =
        pre_.delta_v().cast<T>() + pre_.dv_dbg().cast<T>() * dbg + pre_.dv_dba().cast<T>() * dba;
    const Vec3 delta_p =
        pre_.delta_p().cast<T>() + pre_.dp_dbg().cast<T>() * dbg + pre_.dp_dba().cast<T>() * dba;

    const T t(pre_.duration_s());
    const Vec3 g = gravity_W_.cast<T>();
    const Mat3 R_i = q_i.normalized().toRotationMatrix(), R_j = q_j.normalized().toRotationMatrix();
    Eigen::Matrix<T, 15, 1> r;
    r.template segment<3>(0) = log_so3_t<T>(Mat3(delta_R.transpose() * R_i.transpose() * R_j));
    r.template segment<3>(3) = R_i.transpose() * (v_j - v_i - g * t) - delta_v;
    r.template segment<3>(6) = R_i.transpose() * (p_j - p_i - v_i * t - T(0.5) * g * t * t) - delta_p;
    r.template segment<3>(9) = bg_j - bg_i;
    r.template segment<3>(12) = ba_j - ba_i;
    Eigen::Map<Eigen::Matrix<T, 15, 1>> weighted(residual);
    weighted = sqrt_information_.cast<T>() * r;
    return true;
  }

  static ceres::CostFunction* Create(const ImuPreintegration& pre, const Eigen::Vector3d& gravity_W) {
    return new ceres::AutoDiffCostFunction<ImuError, 15, 7, 9, 7, 9>(new ImuError(pre, gravity_W));
  }

 private:
  ImuPreintegration pre_;
  Eigen::Vector3d gravity_W_;
  Eigen::Matrix<double, 15, 15> sqrt_information_;
};

// A landmark seen by one camera C of a rectified pinhole stereo rig mounted at T_SC:
// residual = (π(T_CS · T_SW · p_W) − uv) / σ [px / px].
class ReprojectionError {
 public:
  ReprojectionError(const Eigen::Vector2d& observed_uv, double fx, double fy, double cx, double cy,
                    const Eigen::Isometry3d& T_SC, double sigma_px)
      : uv_(observed_uv),
        fx_(fx),
        fy_(fy),
        cx_(cx),
        cy_(cy),
        T_CS_(T_SC.inverse()),
        inv_sigma_(1.0 / sigma_px) {}

  template <typename T>
  bool operator()(const T* pose, const T* point, T* residual) const {
    using Vec3 = Eigen::Matrix<T, 3, 1>;
    const Eigen::Map<const Vec3> p_WS(pose), p_W(point);
    const Eigen::Map<const Eigen::Quaternion<T>> q_WS(pose + 3);
    const Vec3 p_S = q_WS.normalized().conjugate() * (p_W - p_WS);
    const Vec3 p_C = T_CS_.linear().cast<T>() * p_S + T_CS_.translation().cast<T>();
    // Behind or on the camera: a large residual instead of a division by ~0.
    if (p_C.z() < T(1e-3)) {
      residual[0] = residual[1] = T(100.0 * inv_sigma_);
      return true;
    }
    residual[0] = (T(fx_) * p_C.x() / p_C.z() + T(cx_) - T(uv_.x())) * T(inv_sigma_);
    residual[1] = (T(fy_) * p_C.y() / p_C.z() + T(cy_) - T(uv_.y())) * T(inv_sigma_);
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector2d& observed_uv, double fx, double fy, double cx,
                                     double cy, const Eigen::Isometry3d& T_SC, double sigma_px) {
    return new ceres::AutoDiffCostFunction<ReprojectionError, 2, 7, 3>(
        new ReprojectionError(observed_uv, fx, fy, cx, cy, T_SC, sigma_px));
  }

 private:
  Eigen::Vector2d uv_;
  double fx_, fy_, cx_, cy_;
  Eigen::Isometry3d T_CS_;
  double inv_sigma_;
};

// A pose-graph edge between poses A and B (slam::relative_pose_error, templated),
// weighted by the square root of its information.
class RelativePoseError {
 public:
  explicit RelativePoseError(const slam::RelativePoseEdge& edge)
      : p_hat_(edge.T_AB.translation()), R_hat_transposed_(edge.T_AB.linear().transpose()) {
    // Information = V D Vᵀ: weighting by D^½ Vᵀ gives rᵀ I r, also where it is near singular.
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eigen(edge.information);
    sqrt_information_ =
        eigen.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal() * eigen.eigenvectors().transpose();
  }

  template <typename T>
  bool operator()(const T* pose_a, const T* pose_b, T* residual) const {
    using Vec3 = Eigen::Matrix<T, 3, 1>;
    using Mat3 = Eigen::Matrix<T, 3, 3>;
    const Eigen::Map<const Vec3> p_WA(pose_a), p_WB(pose_b);
    const Mat3 R_WA = Eigen::Map<const Eigen::Quaternion<T>>(pose_a + 3).normalized().toRotationMatrix();
    const Mat3 R_WB = Eigen::Map<const Eigen::Quaternion<T>>(pose_b + 3).normalized().toRotationMatrix();
    const Mat3 R_hat_t = R_hat_transposed_.cast<T>();
    Eigen::Matrix<T, 6, 1> r;
    r.template head<3>() = R_hat_t * (R_WA.transpose() * (p_WB - p_WA) - p_hat_.cast<T>());
    r.template tail<3>() = log_so3_t<T>(Mat3(R_hat_t * R_WA.transpose() * R_WB));
    Eigen::Map<Eigen::Matrix<T, 6, 1>> whitened(residual);
    whitened = sqrt_information_.cast<T>() * r;
    return true;
  }

  static ceres::CostFunction* Create(const slam::RelativePoseEdge& edge) {
    return new ceres::AutoDiffCostFunction<RelativePoseError, 6, 7, 7>(new RelativePoseError(edge));
  }

 private:
  Eigen::Vector3d p_hat_;
  Eigen::Matrix3d R_hat_transposed_;
  Eigen::Matrix<double, 6, 6> sqrt_information_;
};

}  // namespace canopy::estimator::vio
