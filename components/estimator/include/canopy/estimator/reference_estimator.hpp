// Reference estimators built from ground truth, to develop and test everything
// downstream of the estimator before (and beside) the real visual-inertial SLAM:
//  - truth: the true states, keyframes chosen by distance/rotation thresholds,
//    covisibility edges between keyframes whose camera frusta overlap;
//  - drift: the same with an accumulating, seeded drift (a rigid transform of the
//    world, its yaw and offset growing with distance travelled: locally consistent,
//    as a VIO's estimate is), and simulated loop closures: when the vehicle comes
//    back near an old keyframe and its camera sees what that keyframe saw (facing
//    the same way), the keyframes since are re-estimated (the drift is
//    redistributed along the loop) and published as changed states.
// Neither looks at images: they are honest stand-ins, not estimators.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "canopy/fields.hpp"

namespace canopy::estimator {

struct StateRecord {
  std::uint64_t id = 0;
  std::int64_t stamp_ns = 0;
  Eigen::Isometry3d T_WS = Eigen::Isometry3d::Identity();  // as estimated
  Eigen::Vector3d velocity_W = Eigen::Vector3d::Zero();
  bool keyframe = false;
};

struct CovisibilityEdge {
  std::uint64_t from_id, to_id;
  std::uint32_t shared;  // frustum samples both keyframes see
};

struct EstimateUpdate {
  StateRecord latest;
  std::vector<StateRecord> changed;  // includes latest
  std::vector<CovisibilityEdge> new_edges;
  bool loop_closure = false;
};

// The camera whose views covisibility and loop closures compare.
struct CovisibilityCamera {
  double focal_px = 0;
  int width = 0, height = 0;                               // [px], principal point at the centre
  Eigen::Isometry3d T_SC = Eigen::Isometry3d::Identity();  // the camera in S
  bool IsValid(std::string* error) const;
};

struct ReferenceEstimatorOptions {
  double keyframe_distance_m = 1.0;   // a new keyframe after this much translation…
  double keyframe_rotation_deg = 15;  // …or this much rotation since the last one
  // Covisibility: samples on a grid of image rays × depths in one keyframe's view,
  // counted when the other keyframe's camera sees them too (and faces within 90°).
  // None: no covisibility edges and no loop closures until set_camera.
  std::optional<CovisibilityCamera> camera;
  double covisibility_range_m = 8.0;
  std::uint32_t min_shared = 8;  // of 8 × 6 × 4 = 192 samples
  // Drift (0 = none, i.e. estimator.truth).
  double drift_fraction = 0.0;       // random-walk position drift per distance travelled
  double yaw_drift_deg_per_m = 0.0;  // heading drift; it also bends the estimated track
  // A SLAM matches an old keyframe's landmarks only where its estimate predicts them, so
  // a covisibility edge also needs the two keyframes' estimates to agree within this at
  // the vehicle; farther apart, only place recognition (a loop closure) joins them.
  double match_tolerance_m = 0.4;
  double loop_radius_m = 3.0;             // come back within this of an old keyframe…
  std::uint32_t loop_min_keyframes = 20;  // …at least this many keyframes ago, sharing min_shared
  std::uint64_t seed = 1;

  bool IsValid(std::string* error) const;
  template <class Visit>
  void visit_fields(Visit&& visit) {
    visit(field("keyframe_distance_m", keyframe_distance_m, "new keyframe after this translation [m]",
                Bounds::range(0.01, 100)));
    visit(field("keyframe_rotation_deg", keyframe_rotation_deg, "…or this rotation [deg]",
                Bounds::range(0.1, 180)));
    visit(field("covisibility_range_m", covisibility_range_m, "farthest shared point [m]",
                Bounds::range(0.5, 100)));
    visit(field("min_shared", min_shared, "covisible when this many of 192 view samples are shared",
                Bounds::range(1, 192)));
  }
  // The drift model's (estimator.drift's; estimator.truth has none).
  template <class Visit>
  void visit_drift_fields(Visit&& visit) {
    visit(field("drift_fraction", drift_fraction, "position drift per metre travelled", Bounds::range(0, 1)));
    visit(field("yaw_drift_deg_per_m", yaw_drift_deg_per_m,
                "heading drift [deg per m travelled]; it bends the estimated track too",
                Bounds::range(0, 10)));
    visit(field("match_tolerance_m", match_tolerance_m,
                "covisible only when the two keyframes' drifts differ by less than this at the vehicle [m]",
                Bounds::range(0.01, 100)));
    visit(field("loop_radius_m", loop_radius_m, "loop closure when this close to an old keyframe [m]",
                Bounds::range(0.1, 100)));
    visit(field("loop_min_keyframes", loop_min_keyframes,
                "an old keyframe is at least this many keyframes back", Bounds::range(2, 100000)));
    visit(field("seed", seed, "seed of the drift", Bounds::at_least(0)));
  }
};

class ReferenceEstimator {
 public:
  explicit ReferenceEstimator(const ReferenceEstimatorOptions& options);

  // The camera from now on (e.g. once its intrinsics and mount have arrived); throws
  // std::invalid_argument when it is not valid.
  void set_camera(const CovisibilityCamera& camera);

  // At a frame time, with the true state: the update to publish.
  EstimateUpdate update(std::int64_t stamp_ns, const Eigen::Isometry3d& true_T_WS,
                        const Eigen::Vector3d& true_v_W);
  // The current estimate of a true pose (for odometry between frames).
  Eigen::Isometry3d estimate(const Eigen::Isometry3d& true_T_WS) const;
  Eigen::Vector3d estimate_velocity(const Eigen::Vector3d& true_v_W) const;

  const std::vector<StateRecord>& keyframes() const { return keyframes_; }
  double distance_travelled_m() const { return distance_; }
  // |estimated − true position| at the vehicle's current position.
  double current_drift_m() const;
  std::uint32_t loop_closures() const { return loop_closures_; }

 private:
  struct Drift {  // estimate = R_z(yaw) · truth + offset, see apply()
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    double yaw = 0;
  };
  Eigen::Isometry3d apply(const Drift& drift, const Eigen::Isometry3d& T) const;
  void accumulate_drift(double step_m, const Eigen::Vector3d& true_position);
  std::uint32_t shared_view(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) const;
  std::uint32_t mutual_view(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) const;
  bool close_loop(const Eigen::Isometry3d& true_T_WS, EstimateUpdate& update);

  ReferenceEstimatorOptions options_;
  std::mt19937_64 rng_;
  std::uint64_t next_id_ = 0;
  std::vector<StateRecord> keyframes_;
  std::vector<Eigen::Isometry3d> keyframe_truth_;
  std::vector<Drift> keyframe_drift_;
  Drift drift_;
  Eigen::Vector3d drift_direction_;
  double yaw_sign_ = 1;
  bool has_last_ = false;
  Eigen::Vector3d last_position_;
  double distance_ = 0;
  std::uint32_t loop_closures_ = 0;
  std::size_t last_loop_keyframe_ = 0;
};

}  // namespace canopy::estimator
