// Verifies a place-recognition candidate geometrically before a loop is accepted: the
// candidate keyframe's landmarks (3D points in its camera frame, with their descriptors)
// matched to the current frame's keypoints, and the pose of the current camera that most
// of them agree with.
//
// A revisit in a forest is seldom on the same line: 1–2 m to the side, the trunks'
// silhouettes and the ground change, and a landmark's nearest descriptor is mostly
// another keypoint. So each landmark keeps its few nearest keypoints as candidates, and
// the pose comes from RANSAC over two-point samples in four degrees of freedom (yaw and
// position: the estimates' roll and pitch are gravity's, which visual-inertial odometry
// observes), gated by the drift the estimates may have. A landmark's depth from a short
// stereo baseline is uncertain along its ray by σ_z = z²σ_d/(f b); seen from a metre to
// the side that uncertainty moves its projection by several pixels, so every test uses
// each landmark's own covariance (Mahalanobis distances), not one pixel threshold.
// A pose half the needed landmarks agree with is then grown by search by projection: each
// landmark's nearest keypoints in descriptor where the pose puts it, which recovers the
// landmarks whose nearest descriptors over the whole image are elsewhere.
// Two checks keep false loops out: enough landmarks agree with the pose, and the current
// frame's own stereo depth agrees with the depth the pose gives them (a pose that
// explains the image but not the depth is the wrong place).
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "canopy/estimator/vio/stereo_frontend.hpp"
#include "canopy/fields.hpp"

namespace canopy::estimator::slam {

struct Landmark3d {
  Eigen::Vector3d p_C = Eigen::Vector3d::Zero();  // in the keyframe's camera 1 frame [m]
  vio::Descriptor descriptor{};
};

struct LoopVerificationOptions {
  int max_hamming = 80;              // a candidate match at most this far in descriptor bits
  int candidates_per_landmark = 3;   // the nearest keypoints a landmark may be
  int ransac_iterations = 3000;      // two-point samples at most (fewer once the pose is clear)
  double pixel_sigma_px = 1.0;       // a keypoint's position
  double disparity_sigma_px = 0.15;  // a stereo match's disparity (the landmarks' depth)
  double inlier_chi2 = 9.21;         // Mahalanobis² of an inlier (χ², 2 dof, 99 %)
  // Points whose stereo depth is more uncertain than this share of it take no part (far
  // ones: z ≤ 12 m on the simulator's 9.5 cm × 190 px rig).
  double max_relative_depth_sigma = 0.1;
  int min_inliers = 20;
  double min_stereo_consistent = 0.7;  // of the inliers with a stereo match
  std::uint64_t seed = 1;              // RANSAC's samples
  bool IsValid(std::string* error) const;
  template <class Visit>
  void visit_fields(Visit&& visit) {
    visit(field("max_hamming", max_hamming, "loop matches: largest descriptor distance",
                Bounds::range(1, 256)));
    visit(field("candidates_per_landmark", candidates_per_landmark,
                "loop matches: nearest keypoints kept per landmark", Bounds::range(1, 20)));
    visit(field("ransac_iterations", ransac_iterations, "loop RANSAC two-point samples at most",
                Bounds::range(1, 1000000)));
    visit(field("pixel_sigma_px", pixel_sigma_px, "loop verification: keypoint position noise [px]",
                Bounds::range(0.01, 50)));
    visit(field("disparity_sigma_px", disparity_sigma_px, "loop verification: stereo disparity noise [px]",
                Bounds::range(0.001, 10)));
    visit(field("inlier_chi2", inlier_chi2, "loop verification: Mahalanobis² of an inlier",
                Bounds::range(0.1, 100)));
    visit(field("max_relative_depth_sigma", max_relative_depth_sigma,
                "loop verification: points with a more uncertain depth (σ_z / z) take no part",
                Bounds::range(0.001, 1)));
    visit(field("min_inliers", min_inliers, "loop inliers needed", Bounds::range(4, 100000)));
    visit(field("min_stereo_consistent", min_stereo_consistent,
                "share of the stereo inliers whose depth agrees with the loop pose", Bounds::range(0, 1)));
  }
};

// What the estimates say about the two cameras: their orientations' roll and pitch are
// trusted (W's z is up), their relative yaw and position within the drift budget.
struct LoopPrior {
  Eigen::Isometry3d T_WCold = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_WCnew = Eigen::Isometry3d::Identity();
  double max_position_error_m = 1.0;  // of the current camera's centre
  double max_yaw_error_rad = 0.1;
};

enum class LoopVerdict { accepted, too_few_matches, too_few_inliers, stereo_inconsistent };
constexpr std::array<EnumName<LoopVerdict>, 4> enum_names(LoopVerdict) {
  return {{{LoopVerdict::accepted, "accepted"},
           {LoopVerdict::too_few_matches, "too few descriptor matches"},
           {LoopVerdict::too_few_inliers, "too few landmarks agree with any pose"},
           {LoopVerdict::stereo_inconsistent, "the stereo depth disagrees with the pose"}}};
}

struct LoopVerification {
  LoopVerdict verdict = LoopVerdict::too_few_matches;
  // The current camera 1 in the candidate keyframe's camera 1 frame (when a pose was found).
  Eigen::Isometry3d T_ColdCnew = Eigen::Isometry3d::Identity();
  int matches = 0;  // landmarks with at least one candidate keypoint
  int inliers = 0, stereo_inliers = 0, stereo_consistent = 0;
  int samples = 0;  // two-point RANSAC samples drawn
  // How well the inliers fix the correction (standard deviations in W).
  double yaw_sigma_rad = 0, position_sigma_m = 0;
  bool accepted() const { return verdict == LoopVerdict::accepted; }
};

// `current`: the current frame's keypoints (with their stereo matches) in `camera`.
// Throws std::invalid_argument on invalid options.
LoopVerification verify_loop(const std::vector<Landmark3d>& candidate,
                             const std::vector<vio::Keypoint>& current, const vio::StereoCamera& camera,
                             const LoopPrior& prior, const LoopVerificationOptions& options);

}  // namespace canopy::estimator::slam
