#include "canopy/estimator/slam/relative_pose_edge.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "canopy/estimator/vio/so3.hpp"
#include "canopy/fields.hpp"

namespace canopy::estimator::slam {

namespace {

using Matrix36 = Eigen::Matrix<double, 3, 6>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

// Below this depth a camera does not see a landmark [m].
constexpr double kMinDepthM = 0.1;

// The rows of one view's observation (left u, v and, when seen, right u) differentiated
// by the landmark's camera coordinates p_C, scaled by 1/σ.
Eigen::Matrix<double, 3, 3> projection_jacobian(const Eigen::Vector3d& p_C, const vio::StereoCamera& camera,
                                                bool right, double sigma_px) {
  const double x = p_C.x(), y = p_C.y(), z = p_C.z();
  Eigen::Matrix<double, 3, 3> J = Eigen::Matrix3d::Zero();
  J.row(0) << camera.fx / z, 0, -camera.fx * x / (z * z);
  J.row(1) << 0, camera.fy / z, -camera.fy * y / (z * z);
  if (right) J.row(2) << camera.fx / z, 0, -camera.fx * (x - camera.baseline_m) / (z * z);
  return J / sigma_px;
}

}  // namespace

Eigen::Matrix<double, 6, 1> relative_pose_error(const RelativePoseEdge& edge, const Eigen::Isometry3d& T_AB) {
  const Eigen::Matrix3d R_hat = edge.T_AB.linear();
  Eigen::Matrix<double, 6, 1> r;
  r.head<3>() = R_hat.transpose() * (T_AB.translation() - edge.T_AB.translation());
  r.tail<3>() = vio::log_so3(R_hat.transpose() * T_AB.linear());
  return r;
}

bool RelativePoseEdgeOptions::IsValid(std::string* error) const {
  if (!(sigma_px > 0)) return invalid(error, "sigma_px must be > 0, got ", sigma_px);
  if (!(max_relative_depth_sigma > 0))
    return invalid(error, "max_relative_depth_sigma must be > 0, got ", max_relative_depth_sigma);
  if (min_landmarks < 1) return invalid(error, "min_landmarks must be >= 1, got ", min_landmarks);
  return true;
}

std::optional<RelativePoseEdge> marginalised_relative_pose(const Eigen::Isometry3d& T_WA,
                                                           const Eigen::Isometry3d& T_WB,
                                                           const std::vector<CoObservation>& co_observations,
                                                           const vio::StereoCamera& camera,
                                                           const Eigen::Isometry3d& T_SC,
                                                           const RelativePoseEdgeOptions& options) {
  if (!options.IsValid(nullptr) || !(camera.fx > 0 && camera.fy > 0)) return std::nullopt;
  const double sigma_px = options.sigma_px;
  const double max_variance_fraction = options.max_relative_depth_sigma * options.max_relative_depth_sigma;
  const Eigen::Vector3d centre_A = (T_WA * T_SC).translation();
  const Eigen::Isometry3d T_AW = T_WA.inverse(), T_BW = T_WB.inverse(), T_CS = T_SC.inverse();
  const Eigen::Matrix3d R_CS = T_CS.linear();
  const Eigen::Matrix3d R_CW_A = R_CS * T_AW.linear(), R_CW_B = R_CS * T_BW.linear();
  RelativePoseEdge edge;
  edge.T_AB = T_AW * T_WB;
  Matrix6 information = Matrix6::Zero();
  for (const CoObservation& o : co_observations) {
    const Eigen::Vector3d p_SA = T_AW * o.p_W, p_SB = T_BW * o.p_W;
    const Eigen::Vector3d p_CA = T_CS * p_SA, p_CB = T_CS * p_SB;
    if (!(p_CA.z() > kMinDepthM && p_CB.z() > kMinDepthM)) continue;
    if (!(o.weight_b > 0 && o.weight_b <= 1)) continue;
    // Rows of A (landmark only) and of B (landmark and B's pose, perturbed on the right:
    // p_WB + R_WB δp, R_WB Exp(δφ), so p_S moves by −δp + [p_S]× δφ).
    const Eigen::Matrix3d J_A = projection_jacobian(p_CA, camera, o.right_u_a >= 0, sigma_px);
    const Eigen::Matrix3d J_B =
        projection_jacobian(p_CB, camera, o.right_u_b >= 0, sigma_px / std::sqrt(o.weight_b));
    const Eigen::Matrix3d dA_dl = J_A * R_CW_A;
    const Eigen::Matrix3d dB_dl = J_B * R_CW_B;
    Matrix36 dB_dpose;
    dB_dpose.leftCols<3>() = -J_B * R_CS;
    dB_dpose.rightCols<3>() = J_B * R_CS * vio::hat(p_SB);
    const Eigen::Matrix3d H_ll = dA_dl.transpose() * dA_dl + dB_dl.transpose() * dB_dl;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> landmark(H_ll);
    if (!(landmark.eigenvalues()(0) > 1e-9 * landmark.eigenvalues()(2))) continue;  // not pinned down
    // The landmark's covariance, for the depth gate and the Schur complement alike.
    const Eigen::Matrix3d H_ll_inverse = landmark.eigenvectors() *
                                         landmark.eigenvalues().cwiseInverse().asDiagonal() *
                                         landmark.eigenvectors().transpose();
    const Eigen::Vector3d ray = o.p_W - centre_A;
    const double ray_m = ray.norm();
    const Eigen::Vector3d along = ray / ray_m;
    if (along.dot(H_ll_inverse * along) > max_variance_fraction * ray_m * ray_m)
      continue;  // depth too loosely fixed for a linearisation
    const Eigen::Matrix<double, 6, 3> H_pl = dB_dpose.transpose() * dB_dl;
    information += dB_dpose.transpose() * dB_dpose - H_pl * H_ll_inverse * H_pl.transpose();
    ++edge.landmarks;
  }
  if (edge.landmarks < options.min_landmarks) return std::nullopt;
  edge.information = 0.5 * (information + information.transpose());
  const Eigen::SelfAdjointEigenSolver<Matrix6> constrained(edge.information);
  if (!(constrained.eigenvalues()(0) > 1e-9 * constrained.eigenvalues()(5))) return std::nullopt;
  return edge;
}

}  // namespace canopy::estimator::slam
