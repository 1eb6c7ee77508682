// Verifies a place-recognition candidate geometrically, as OKVIS2 does before it accepts
// a loop: the candidate keyframe's landmarks (3D points in its camera frame, with their
// descriptors) matched to the current frame's keypoints by descriptor alone (the place
// may lie metres from where the drifted estimate puts it), a pose of the current camera
// from seeded RANSAC PnP refined on its inliers, then two checks against false loops —
// most matches must agree with that pose (a repeated texture gives matches that do not),
// and the current frame's own stereo depth must agree with the depth the pose gives its
// inliers (a pose that explains the image but not the depth is the wrong place).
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
  int max_hamming = 50;  // a descriptor match at most this far
  double ratio = 0.8;    // and clearly closer than the second best (Lowe's test)
  int ransac_iterations = 300;
  double ransac_threshold_px = 2.0;  // reprojection error of an inlier
  int min_inliers = 20;
  double min_inlier_ratio = 0.7;       // of the matches (OKVIS2's)
  double stereo_tolerance = 0.1;       // relative depth disagreement of a stereo-consistent inlier
  double min_stereo_consistent = 0.7;  // of the inliers with a stereo match
  std::uint64_t seed = 1;              // RANSAC's samples
  bool IsValid(std::string* error) const;
  template <class Visit>
  void visit_fields(Visit&& visit) {
    visit(field("max_hamming", max_hamming, "loop matches: largest descriptor distance",
                Bounds::range(1, 256)));
    visit(
        field("ratio", ratio, "loop matches: best / second-best distance below this", Bounds::range(0.1, 1)));
    visit(field("ransac_iterations", ransac_iterations, "loop PnP RANSAC iterations",
                Bounds::range(1, 100000)));
    visit(field("ransac_threshold_px", ransac_threshold_px, "loop PnP inlier reprojection error [px]",
                Bounds::range(0.1, 50)));
    visit(field("min_inliers", min_inliers, "loop PnP inliers needed", Bounds::range(4, 100000)));
    visit(field("min_inlier_ratio", min_inlier_ratio, "loop PnP inliers as a share of the matches",
                Bounds::range(0, 1)));
    visit(field("stereo_tolerance", stereo_tolerance,
                "relative depth disagreement of an inlier with its stereo depth", Bounds::range(0.001, 1)));
    visit(field("min_stereo_consistent", min_stereo_consistent,
                "share of the stereo inliers whose depth agrees with the loop pose", Bounds::range(0, 1)));
  }
};

enum class LoopVerdict { accepted, too_few_matches, too_few_inliers, low_inlier_ratio, stereo_inconsistent };
constexpr std::array<EnumName<LoopVerdict>, 5> enum_names(LoopVerdict) {
  return {{{LoopVerdict::accepted, "accepted"},
           {LoopVerdict::too_few_matches, "too few descriptor matches"},
           {LoopVerdict::too_few_inliers, "too few PnP inliers"},
           {LoopVerdict::low_inlier_ratio, "too small a share of the matches agree"},
           {LoopVerdict::stereo_inconsistent, "the stereo depth disagrees with the pose"}}};
}

struct LoopVerification {
  LoopVerdict verdict = LoopVerdict::too_few_matches;
  // The current camera 1 in the candidate keyframe's camera 1 frame (when a pose was found).
  Eigen::Isometry3d T_ColdCnew = Eigen::Isometry3d::Identity();
  int matches = 0, inliers = 0, stereo_inliers = 0, stereo_consistent = 0;
  bool accepted() const { return verdict == LoopVerdict::accepted; }
};

// `current`: the current frame's keypoints (with their stereo matches) in `camera`.
// Throws std::invalid_argument on invalid options.
LoopVerification verify_loop(const std::vector<Landmark3d>& candidate,
                             const std::vector<vio::Keypoint>& current, const vio::StereoCamera& camera,
                             const LoopVerificationOptions& options);

}  // namespace canopy::estimator::slam
