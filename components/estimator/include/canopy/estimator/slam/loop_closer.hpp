// Loop closing over the keyframes an estimator hands over (issue 18): every keyframe is
// kept with its bag of words and its own stereo landmarks; a new keyframe queries the
// database for places it may revisit — not the recent ones (the window sees those) and
// only where the drift budget allows the estimate to be — verifies the best candidates
// geometrically, and a loop is accepted only when recent keyframes verified places that
// agree on the correction (DetectionConsistency: a single detection is how false loops
// get in). An accepted loop bends the keyframe chain since the revisited keyframe in
// closed form (correct_loop), and the closer reports every keyframe it moved.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "canopy/estimator/slam/detection_consistency.hpp"
#include "canopy/estimator/slam/keyframe_database.hpp"
#include "canopy/estimator/slam/loop_correction.hpp"
#include "canopy/estimator/slam/loop_verification.hpp"
#include "canopy/estimator/slam/vocabulary.hpp"
#include "canopy/fields.hpp"

namespace canopy::estimator::slam {

struct LoopCloserOptions {
  double min_age_s = 20;         // a candidate is at least this much older than the query
  int max_candidates = 3;        // verified per keyframe, best score first
  double view_distance_m = 4.0;  // a revisit sees the place from up to this far
  // A revisit looks the same way, within this angle of the optical axes: the far side of
  // the same trunks shares the forest's texture but not its geometry, and such views
  // verified with a rotation 5-7 degrees off (Table I's false loops, all near 180).
  double max_view_angle_deg = 90;
  // A moved keyframe is reported when it moved more than this.
  double moved_position_m = 0.001;
  double moved_rotation_deg = 0.05;
  DetectionConsistencyOptions consistency;
  LoopVerificationOptions verification;
  LoopCorrectionOptions correction;
  bool IsValid(std::string* error) const;
  // A keyframe moved from `before` to `after` by more than the thresholds above.
  bool moved(const Eigen::Isometry3d& before, const Eigen::Isometry3d& after) const;
  template <class Visit>
  void visit_fields(Visit&& visit) {
    visit(field("min_age_s", min_age_s, "loop candidates: at least this much older than the keyframe [s]",
                Bounds::range(0, 1e6)));
    visit(field("max_candidates", max_candidates, "loop candidates verified per keyframe",
                Bounds::range(1, 100)));
    visit(field("view_distance_m", view_distance_m,
                "loop candidates: farthest a revisit sees the place from, beyond the drift budget [m]",
                Bounds::range(0, 100)));
    visit(field("max_view_angle_deg", max_view_angle_deg,
                "loop candidates: largest angle between the optical axes of a revisit and the place [deg]",
                Bounds::range(0, 180)));
    consistency.visit_fields(visit);
    verification.visit_fields(visit);
    correction.visit_fields(visit);
  }
};

// What an estimator hands over of a keyframe: its pose as estimated and its keypoints
// with their stereo matches (the landmarks verification needs come from these).
struct KeyframeObservation {
  std::uint64_t id = 0;  // increasing
  double t_s = 0;
  Eigen::Isometry3d T_WS = Eigen::Isometry3d::Identity();
  std::vector<vio::Keypoint> keypoints;
};

struct LoopClosure {
  std::uint64_t revisited = 0, current = 0;  // keyframe ids
  double revisited_t_s = 0, current_t_s = 0;
  LoopVerification verification;  // of the current against the revisited
  // What the verification measured: the current body frame in the revisited one.
  Eigen::Isometry3d T_SrevisitedScurrent = Eigen::Isometry3d::Identity();
  LoopCorrection correction;
  std::vector<std::pair<std::uint64_t, Eigen::Isometry3d>> moved;  // keyframes and their new T_WS
  bool accepted() const { return correction.accepted; }
};

// The stages of the last keyframe added [ms].
struct LoopClosingTimings {
  double recognition_ms = 0;   // keeping the keyframe (words, landmarks) and the query
  double verification_ms = 0;  // of every candidate verified
  double correction_ms = 0;    // of an accepted or refused loop
};

struct LoopCloserCounters {
  std::uint64_t queries = 0, candidates = 0, verifications = 0, verified = 0;
  std::uint64_t accepted = 0, refused_by_budget = 0;
};

class LoopCloser {
 public:
  // `T_SC`: camera 1 in the body frame S; `camera`: the rectified pair the keypoints are
  // in. Throws std::invalid_argument on invalid options or camera.
  LoopCloser(const LoopCloserOptions& options, Vocabulary vocabulary, const vio::StereoCamera& camera,
             const Eigen::Isometry3d& T_SC);

  // Looks for a loop from `keyframe`, then keeps it: a closure when places were
  // detected consistently (refused, with the reason, when the drift budget cannot explain
  // its error). Throws std::invalid_argument when its id is not greater than the last one's.
  std::optional<LoopClosure> add_keyframe(const KeyframeObservation& keyframe);
  // The estimator refined a kept keyframe (while it was in its window). Unknown ids are
  // ignored: a keyframe the closer never saw has nothing to move.
  void set_pose(std::uint64_t id, const Eigen::Isometry3d& T_WS);

  std::optional<Eigen::Isometry3d> pose(std::uint64_t id) const;
  const LoopCloserOptions& options() const { return options_; }
  // The kept keyframe the last added one verified against, if any (confirmed or not).
  const std::optional<std::uint64_t>& last_verified_place() const { return last_verified_place_; }
  std::size_t keyframes() const { return keyframes_.size(); }
  const LoopCloserCounters& counters() const { return counters_; }
  const LoopClosingTimings& last_timings() const { return timings_; }

 private:
  struct Kept {
    double t_s = 0;
    Eigen::Isometry3d T_WS = Eigen::Isometry3d::Identity();
    double travelled_m = 0;  // along the kept chain, from the first keyframe
    std::vector<Landmark3d> landmarks;
  };
  // The place `keyframe` sees verified, with its corner keypoints, against the best
  // eligible candidate, if any.
  std::optional<std::pair<std::uint64_t, LoopVerification>> verified_place(
      const KeyframeObservation& keyframe, const std::vector<vio::Keypoint>& corners, const BowVector& bow,
      double travelled_m);
  // Where a verification puts the current keyframe's body frame in W.
  Eigen::Isometry3d measured_pose(std::uint64_t revisited, const LoopVerification& verification) const;
  LoopClosure close(std::uint64_t revisited, const KeyframeObservation& keyframe,
                    const LoopVerification& verification);

  LoopCloserOptions options_;
  Vocabulary vocabulary_;
  vio::StereoCamera camera_;
  Eigen::Isometry3d T_SC_;
  KeyframeDatabase database_;
  std::map<std::uint64_t, Kept> keyframes_;  // ordered: the chain in the order flown
  DetectionConsistency consistency_;
  std::optional<std::uint64_t> last_verified_place_;
  LoopCloserCounters counters_;
  LoopClosingTimings timings_;
};

}  // namespace canopy::estimator::slam
