// A pose-graph edge from co-observations (OKVIS2's pose-graph frames): when a keyframe
// leaves the realtime window, what its landmarks said about its pose relative to a
// covisible keyframe is kept as a relative-pose error with 6 residuals — the landmarks
// Schur-complemented out of the two keyframes' stereo reprojection errors at the current
// estimate, keyframe A held as the reference (a relative pose has no absolute gauge).
// The error of a relative pose T_AB is r = [R̂ᵀ(p_AB − p̂); Log(R̂ᵀ R_AB)] in B's frame,
// R̂, p̂ the edge's measurement, weighted by the edge's information (inverse covariance of
// r under the reprojection noise).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "canopy/estimator/vio/stereo_frontend.hpp"

namespace canopy::estimator::slam {

// A landmark seen by both keyframes: the left pixel, and the right image's u (< 0: left
// only) in each.
struct CoObservation {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Vector2d uv_a = Eigen::Vector2d::Zero(), uv_b = Eigen::Vector2d::Zero();
  double right_u_a = -1, right_u_b = -1;
};

struct RelativePoseEdge {
  Eigen::Isometry3d T_AB = Eigen::Isometry3d::Identity();  // measured: B's body pose in A's
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();  // of r (δp, δφ)
  int landmarks = 0;  // the co-observations that constrain it
};

// Residual r of a relative pose against the edge's measurement (see above).
Eigen::Matrix<double, 6, 1> relative_pose_error(const RelativePoseEdge& edge, const Eigen::Isometry3d& T_AB);

// The edge between body poses T_WA and T_WB (camera 1 mounted at T_SC) from their
// co-observations with pixel noise sigma_px, linearised at the current estimate (the
// landmarks' p_W, the poses). Landmarks behind either camera, or that the observations
// do not pin down (e.g. left-only in both with no parallax), are left out. nullopt when
// fewer than min_landmarks remain, the relative pose is not fully constrained, sigma_px
// is not > 0 or the camera has no focal lengths.
std::optional<RelativePoseEdge> marginalised_relative_pose(const Eigen::Isometry3d& T_WA,
                                                           const Eigen::Isometry3d& T_WB,
                                                           const std::vector<CoObservation>& co_observations,
                                                           const vio::StereoCamera& camera,
                                                           const Eigen::Isometry3d& T_SC, double sigma_px,
                                                           int min_landmarks = 3);

}  // namespace canopy::estimator::slam
