#include "canopy/estimator/reference_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace canopy::estimator {

bool ReferenceEstimatorOptions::IsValid(std::string* error) const {
  const auto fail = [error](const char* what, auto value) {
    return invalid(error, "ReferenceEstimatorOptions: ", what, ", got ", value);
  };
  if (!(keyframe_distance_m > 0)) return fail("keyframe_distance_m must be > 0", keyframe_distance_m);
  if (!(keyframe_rotation_deg > 0)) return fail("keyframe_rotation_deg must be > 0", keyframe_rotation_deg);
  if (camera && !camera->IsValid(error)) return false;
  if (!(covisibility_range_m > 0)) return fail("covisibility_range_m must be > 0", covisibility_range_m);
  if (min_shared < 1) return fail("min_shared must be >= 1", min_shared);
  if (!(drift_fraction >= 0)) return fail("drift_fraction must be >= 0", drift_fraction);
  if (!(yaw_drift_deg_per_m >= 0)) return fail("yaw_drift_deg_per_m must be >= 0", yaw_drift_deg_per_m);
  if (!(match_tolerance_m > 0)) return fail("match_tolerance_m must be > 0", match_tolerance_m);
  if (!(loop_radius_m > 0)) return fail("loop_radius_m must be > 0", loop_radius_m);
  if (loop_min_keyframes < 2) return fail("loop_min_keyframes must be >= 2", loop_min_keyframes);
  return true;
}

bool CovisibilityCamera::IsValid(std::string* error) const {
  if (focal_px > 0 && width > 0 && height > 0 && T_SC.matrix().allFinite()) return true;
  if (error != nullptr) {
    *error = "CovisibilityCamera: needs focal_px, width, height > 0 and a finite T_SC, got focal_px " +
             std::to_string(focal_px) + ", " + std::to_string(width) + "×" + std::to_string(height);
  }
  return false;
}

void ReferenceEstimator::set_camera(const CovisibilityCamera& camera) {
  std::string error;
  if (!camera.IsValid(&error)) throw std::invalid_argument(error);
  options_.camera = camera;
}

ReferenceEstimator::ReferenceEstimator(const ReferenceEstimatorOptions& options)
    : options_(options), rng_(options.seed) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  std::normal_distribution<double> normal;
  drift_direction_ = Eigen::Vector3d(normal(rng_), normal(rng_), 0.3 * normal(rng_)).normalized();
  yaw_sign_ = normal(rng_) < 0 ? -1.0 : 1.0;
}

// The estimate is the true pose seen through a rigid transform of W: the yaw error
// rotates about W's z axis, then the offset. Rigid, so that what the camera sees maps
// consistently with where the vehicle believes it is (a real VIO drifts this way too;
// an orientation error alone would smear every trunk across the map).
Eigen::Isometry3d ReferenceEstimator::apply(const Drift& drift, const Eigen::Isometry3d& T) const {
  const Eigen::AngleAxisd yaw(drift.yaw, Eigen::Vector3d::UnitZ());
  Eigen::Isometry3d estimate = T;
  estimate.linear() = yaw * T.linear();
  estimate.translation() = yaw * T.translation() + drift.offset;
  return estimate;
}

Eigen::Isometry3d ReferenceEstimator::estimate(const Eigen::Isometry3d& true_T_WS) const {
  return apply(drift_, true_T_WS);
}

// The rate of the estimated position, as a VIO's velocity is: the true velocity through
// the yaw error, plus the drift's own rate (drift_fraction of the speed along the drift
// direction; the yaw part of the offset only keeps the estimate continuous). Without the
// second term the estimate fell behind a reference at v_max by up to 1 % of the speed,
// which a controller that trusts the velocity never closes.
Eigen::Vector3d ReferenceEstimator::estimate_velocity(const Eigen::Vector3d& true_v_W) const {
  return Eigen::AngleAxisd(drift_.yaw, Eigen::Vector3d::UnitZ()) * true_v_W +
         options_.drift_fraction * true_v_W.norm() * drift_direction_;
}

double ReferenceEstimator::current_drift_m() const {
  if (!has_last_) return 0.0;
  return (estimate(Eigen::Isometry3d(Eigen::Translation3d(last_position_))).translation() - last_position_)
      .norm();
}

// Each step moves the estimate along the estimated heading (so the yaw error bends the
// estimated track, as it does in a VIO), plus a random walk of drift_fraction · step
// along a slowly wandering direction. The estimate stays continuous: the offset takes
// up the change of yaw at the vehicle's position.
void ReferenceEstimator::accumulate_drift(double step_m, const Eigen::Vector3d& true_position) {
  if (options_.drift_fraction == 0 && options_.yaw_drift_deg_per_m == 0) return;
  std::normal_distribution<double> normal;
  const Eigen::Vector3d wander(normal(rng_), normal(rng_), 0.3 * normal(rng_));
  drift_direction_ = (drift_direction_ + 0.05 * std::sqrt(step_m) * wander).normalized();
  const double yaw = drift_.yaw + yaw_sign_ * options_.yaw_drift_deg_per_m * M_PI / 180.0 * step_m;
  const Eigen::Vector3d continued = Eigen::AngleAxisd(drift_.yaw, Eigen::Vector3d::UnitZ()) * true_position;
  const Eigen::Vector3d turned = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * true_position;
  drift_.offset += continued - turned + options_.drift_fraction * step_m * drift_direction_;
  drift_.yaw = yaw;
}

std::uint32_t ReferenceEstimator::shared_view(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) const {
  if (!options_.camera) return 0;
  const CovisibilityCamera& camera = *options_.camera;
  const Eigen::Isometry3d T_WCa = a * camera.T_SC, T_CbW = (b * camera.T_SC).inverse();
  // Cameras facing more than 90° apart see the trunks from different sides: nothing to match.
  const Eigen::Vector3d axis_a = T_WCa.linear().col(2), axis_b = (b * camera.T_SC).linear().col(2);
  if (axis_a.dot(axis_b) <= 0) return 0;
  const double f = camera.focal_px, w = camera.width, h = camera.height;
  std::uint32_t shared = 0;
  for (int i = 0; i < 8; ++i) {
    for (int j = 0; j < 6; ++j) {
      const double u = (i + 0.5) / 8 * w, v = (j + 0.5) / 6 * h;
      for (const double depth : {1.0, 2.5, 5.0, 8.0}) {
        if (depth > options_.covisibility_range_m) continue;
        const Eigen::Vector3d in_a((u - w / 2) / f * depth, (v - h / 2) / f * depth, depth);
        const Eigen::Vector3d in_b = T_CbW * (T_WCa * in_a);
        if (in_b.z() < 0.2 || in_b.z() > options_.covisibility_range_m) continue;
        const double ub = f * in_b.x() / in_b.z() + w / 2, vb = f * in_b.y() / in_b.z() + h / 2;
        if (ub >= 0 && ub < w && vb >= 0 && vb < h) ++shared;
      }
    }
  }
  return shared;
}

// What both views see of each other's samples: the lesser of the two directions.
std::uint32_t ReferenceEstimator::mutual_view(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) const {
  return std::min(shared_view(a, b), shared_view(b, a));
}

bool ReferenceEstimator::close_loop(const Eigen::Isometry3d& true_T_WS, EstimateUpdate& update) {
  if (options_.drift_fraction == 0 && options_.yaw_drift_deg_per_m == 0) return false;
  const std::size_t n = keyframes_.size();
  if (n < options_.loop_min_keyframes + 1 || n - last_loop_keyframe_ < options_.loop_min_keyframes)
    return false;
  // The oldest keyframe near the current true position, old enough to be a loop, and
  // seeing the same place: a camera coming back the other way sees the trunks from
  // their other side, which no place recognition matches.
  for (std::size_t old = 0; old + options_.loop_min_keyframes < n; ++old) {
    if ((keyframe_truth_[old].translation() - true_T_WS.translation()).norm() > options_.loop_radius_m)
      continue;
    if (mutual_view(keyframe_truth_[old], true_T_WS) < options_.min_shared) continue;
    // Recognised: the drift since `old` is spread linearly over the keyframes in between.
    const Drift at_old = keyframe_drift_[old];
    const Drift error{drift_.offset - at_old.offset, drift_.yaw - at_old.yaw};
    for (std::size_t k = old + 1; k < n; ++k) {
      const double share = static_cast<double>(k - old) / static_cast<double>(n - old);
      keyframe_drift_[k] =
          Drift{keyframe_drift_[k].offset - share * error.offset, keyframe_drift_[k].yaw - share * error.yaw};
      keyframes_[k].T_WS = apply(keyframe_drift_[k], keyframe_truth_[k]);
      update.changed.push_back(keyframes_[k]);
    }
    drift_ = at_old;  // relative to the recognised place, the estimate is right again
    last_loop_keyframe_ = n;
    ++loop_closures_;
    return true;
  }
  return false;
}

EstimateUpdate ReferenceEstimator::update(std::int64_t stamp_ns, const Eigen::Isometry3d& true_T_WS,
                                          const Eigen::Vector3d& true_v_W) {
  if (has_last_) {
    const double step = (true_T_WS.translation() - last_position_).norm();
    distance_ += step;
    accumulate_drift(step, true_T_WS.translation());
  }
  has_last_ = true;
  last_position_ = true_T_WS.translation();

  EstimateUpdate update;
  update.loop_closure = close_loop(true_T_WS, update);
  StateRecord state{next_id_++, stamp_ns, estimate(true_T_WS), estimate_velocity(true_v_W), false};
  const bool first = keyframe_truth_.empty();
  if (first ||
      (keyframe_truth_.back().translation() - true_T_WS.translation()).norm() >=
          options_.keyframe_distance_m ||
      Eigen::AngleAxisd(keyframe_truth_.back().rotation().transpose() * true_T_WS.rotation()).angle() >=
          options_.keyframe_rotation_deg * M_PI / 180.0) {
    state.keyframe = true;
    const Eigen::Vector3d estimated = estimate(true_T_WS).translation();
    for (std::size_t k = 0; k < keyframes_.size(); ++k) {
      if ((keyframe_truth_[k].translation() - true_T_WS.translation()).norm() >
          2 * options_.covisibility_range_m)
        continue;
      if ((apply(keyframe_drift_[k], true_T_WS).translation() - estimated).norm() >
          options_.match_tolerance_m)
        continue;
      const std::uint32_t shared = mutual_view(keyframe_truth_[k], true_T_WS);
      if (shared >= options_.min_shared) update.new_edges.push_back({keyframes_[k].id, state.id, shared});
    }
    keyframes_.push_back(state);
    keyframe_truth_.push_back(true_T_WS);
    keyframe_drift_.push_back(drift_);
  }
  update.latest = state;
  update.changed.push_back(state);
  return update;
}

}  // namespace canopy::estimator
