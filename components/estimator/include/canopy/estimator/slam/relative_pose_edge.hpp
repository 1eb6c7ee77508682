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
#include <string>
#include <vector>

#include "canopy/estimator/vio/stereo_frontend.hpp"

namespace canopy::estimator::slam {

// A landmark seen by both keyframes: the left pixel, and the right image's u (< 0: left
// only) in each. B's observation enters with the share weight_b of its information: ½
// when it also stays in the estimator as a reprojection error (OKVIS2's duplicated
// observations), so that it is not counted twice in full.
struct CoObservation {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Vector2d uv_a = Eigen::Vector2d::Zero(), uv_b = Eigen::Vector2d::Zero();
  double right_u_a = -1, right_u_b = -1;
  double weight_b = 1;
};

struct RelativePoseEdge {
  Eigen::Isometry3d T_AB = Eigen::Isometry3d::Identity();  // measured: B's body pose in A's
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();  // of r (δp, δφ)
  int landmarks = 0;  // the co-observations that constrain it
};

// Residual r of a relative pose against the edge's measurement (see above).
Eigen::Matrix<double, 6, 1> relative_pose_error(const RelativePoseEdge& edge, const Eigen::Isometry3d& T_AB);

struct RelativePoseEdgeOptions {
  double sigma_px = 1.0;  // keypoint noise
  // A landmark enters only where the two views fix its depth along A's ray to this
  // fraction of it (1σ of the linearised landmark): farther, its projection is too far
  // from linear over its uncertainty for an edge linearised at one estimate, which would
  // then claim the relative pose along the ray far better known than it is.
  double max_relative_depth_sigma = 0.05;
  int min_landmarks = 3;
  bool IsValid(std::string* error) const;
};

// The edge between body poses T_WA and T_WB (camera 1 mounted at T_SC) from their
// co-observations, linearised at the current estimate (the landmarks' p_W, the poses).
// Landmarks behind either camera, that the observations do not pin down (e.g. left-only
// in both with no parallax) or whose depth they fix too loosely are left out. nullopt
// when fewer than min_landmarks remain, the relative pose is not fully constrained, the
// options are invalid or the camera has no focal lengths. A weight_b not in (0, 1]
// leaves its landmark out.
std::optional<RelativePoseEdge> marginalised_relative_pose(const Eigen::Isometry3d& T_WA,
                                                           const Eigen::Isometry3d& T_WB,
                                                           const std::vector<CoObservation>& co_observations,
                                                           const vio::StereoCamera& camera,
                                                           const Eigen::Isometry3d& T_SC,
                                                           const RelativePoseEdgeOptions& options = {});

}  // namespace canopy::estimator::slam
