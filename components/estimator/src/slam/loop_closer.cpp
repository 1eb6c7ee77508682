#include "canopy/estimator/slam/loop_closer.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "canopy/estimator/vio/so3.hpp"

namespace canopy::estimator::slam {

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

}  // namespace

bool LoopCloserOptions::IsValid(std::string* error) const {
  const auto fail = [error](const char* what, auto value) {
    return invalid(error, "LoopCloserOptions: ", what, ", got ", value);
  };
  if (!(min_age_s >= 0)) return fail("min_age_s must be >= 0", min_age_s);
  if (max_candidates < 1) return fail("max_candidates must be >= 1", max_candidates);
  if (!(view_distance_m >= 0)) return fail("view_distance_m must be >= 0", view_distance_m);
  if (!(max_view_angle_deg >= 0 && max_view_angle_deg <= 180))
    return fail("max_view_angle_deg must be in [0, 180]", max_view_angle_deg);
  if (!(moved_position_m >= 0)) return fail("moved_position_m must be >= 0", moved_position_m);
  if (!(moved_rotation_deg >= 0)) return fail("moved_rotation_deg must be >= 0", moved_rotation_deg);
  return consistency.IsValid(error) && verification.IsValid(error) && correction.IsValid(error);
}

bool LoopCloserOptions::moved(const Eigen::Isometry3d& before, const Eigen::Isometry3d& after) const {
  const double moved_m = (after.translation() - before.translation()).norm();
  const double turned_deg = vio::log_so3(after.linear() * before.linear().transpose()).norm() * 180 / M_PI;
  return moved_m > moved_position_m || turned_deg > moved_rotation_deg;
}

LoopCloser::LoopCloser(const LoopCloserOptions& options, Vocabulary vocabulary,
                       const vio::StereoCamera& camera, const Eigen::Isometry3d& T_SC)
    : options_(options),
      vocabulary_(std::move(vocabulary)),
      camera_(camera),
      T_SC_(T_SC),
      consistency_(options.consistency) {
  std::string error;
  if (!options.IsValid(&error) || !camera.IsValid(&error)) throw std::invalid_argument(error);
}

std::optional<LoopClosure> LoopCloser::add_keyframe(const KeyframeObservation& keyframe) {
  if (!keyframes_.empty() && keyframe.id <= keyframes_.rbegin()->first)
    throw std::invalid_argument("LoopCloser::add_keyframe: keyframe " + std::to_string(keyframe.id) +
                                " is not newer than keyframe " + std::to_string(keyframes_.rbegin()->first));
  timings_ = {};
  const auto recognition_start = Clock::now();
  Kept kept{keyframe.t_s, keyframe.T_WS, 0.0, {}};
  if (!keyframes_.empty()) {
    const Kept& last = keyframes_.rbegin()->second;
    kept.travelled_m = last.travelled_m + (keyframe.T_WS.translation() - last.T_WS.translation()).norm();
  }
  // Every keypoint describes the place; only corners, which sit where they are, verify it.
  std::vector<vio::Descriptor> descriptors;
  std::vector<vio::Keypoint> corners;
  descriptors.reserve(keyframe.keypoints.size());
  for (const vio::Keypoint& k : keyframe.keypoints) {
    descriptors.push_back(k.descriptor);
    if (!k.corner) continue;
    corners.push_back(k);
    if (!k.has_stereo()) continue;
    const Eigen::Vector3d p_C = vio::triangulate(camera_, k.uv, k.right_u);
    if (p_C.allFinite() && p_C.z() > 0) kept.landmarks.push_back({p_C, k.descriptor});
  }
  const BowVector bow = vocabulary_.transform(descriptors);
  timings_.recognition_ms = ms_since(recognition_start);
  const double travelled_m = kept.travelled_m;
  keyframes_.emplace(keyframe.id, std::move(kept));

  std::optional<LoopClosure> closure;
  const auto place = verified_place(keyframe, corners, bow, travelled_m);
  last_verified_place_.reset();
  if (place) last_verified_place_ = place->first;
  if (!place) {
    consistency_.miss();
  } else if (consistency_.detect(keyframe.T_WS, measured_pose(place->first, place->second))) {
    const auto correction_start = Clock::now();
    closure = close(place->first, keyframe, place->second);
    timings_.correction_ms = ms_since(correction_start);
  }
  database_.add(keyframe.id, bow);
  return closure;
}

std::optional<std::pair<std::uint64_t, LoopVerification>> LoopCloser::verified_place(
    const KeyframeObservation& keyframe, const std::vector<vio::Keypoint>& corners, const BowVector& bow,
    double travelled_m) {
  ++counters_.queries;
  const Eigen::Isometry3d T_WC = keyframe.T_WS * T_SC_;
  const double min_axis_cosine = std::cos(options_.max_view_angle_deg * M_PI / 180);
  const LoopCorrectionOptions& budget = options_.correction;
  // Old enough, looking the same way, and where the drift since then lets the estimate be.
  auto eligible = [&](std::uint64_t id) {
    const Kept& old = keyframes_.at(id);
    if (old.t_s > keyframe.t_s - options_.min_age_s) return false;
    const Eigen::Isometry3d T_WCold = old.T_WS * T_SC_;
    if (T_WCold.linear().col(2).dot(T_WC.linear().col(2)) < min_axis_cosine) return false;
    const double drift_m = budget.position_budget_m(travelled_m - old.travelled_m);
    return (T_WCold.translation() - T_WC.translation()).norm() <= drift_m + options_.view_distance_m;
  };
  const auto query_start = Clock::now();
  const auto candidates = database_.query(bow, static_cast<std::size_t>(options_.max_candidates), eligible);
  timings_.recognition_ms += ms_since(query_start);
  counters_.candidates += candidates.size();
  for (const PlaceCandidate& c : candidates) {
    ++counters_.verifications;
    const auto verification_start = Clock::now();
    const Kept& old = keyframes_.at(c.keyframe);
    const double since_m = travelled_m - old.travelled_m;
    const LoopPrior prior{old.T_WS * T_SC_, keyframe.T_WS * T_SC_, budget.position_budget_m(since_m),
                          budget.rotation_budget_deg(since_m) * M_PI / 180};
    const LoopVerification v = verify_loop(old.landmarks, corners, camera_, prior, options_.verification);
    timings_.verification_ms += ms_since(verification_start);
    if (!v.accepted()) continue;
    ++counters_.verified;
    return std::make_pair(c.keyframe, v);
  }
  return std::nullopt;
}

Eigen::Isometry3d LoopCloser::measured_pose(std::uint64_t revisited,
                                            const LoopVerification& verification) const {
  return keyframes_.at(revisited).T_WS * T_SC_ * verification.T_ColdCnew * T_SC_.inverse();
}

LoopClosure LoopCloser::close(std::uint64_t revisited, const KeyframeObservation& keyframe,
                              const LoopVerification& verification) {
  LoopClosure closure;
  closure.revisited = revisited;
  closure.current = keyframe.id;
  closure.revisited_t_s = keyframes_.at(revisited).t_s;
  closure.current_t_s = keyframe.t_s;
  closure.verification = verification;
  closure.T_SrevisitedScurrent = T_SC_ * verification.T_ColdCnew * T_SC_.inverse();
  const Eigen::Isometry3d T_WS_measured = measured_pose(revisited, verification);
  std::vector<std::uint64_t> ids;
  std::vector<Eigen::Isometry3d> chain;
  for (auto it = keyframes_.find(revisited); it != keyframes_.end(); ++it) {
    ids.push_back(it->first);
    chain.push_back(it->second.T_WS);
  }
  closure.correction = correct_loop(chain, T_WS_measured, options_.correction);
  if (!closure.correction.accepted) {
    ++counters_.refused_by_budget;
    return closure;
  }
  ++counters_.accepted;
  for (std::size_t k = 1; k < ids.size(); ++k) {
    Kept& kept = keyframes_.at(ids[k]);
    const Eigen::Isometry3d& corrected = closure.correction.chain[k];
    const bool moved = options_.moved(kept.T_WS, corrected);
    kept.T_WS = corrected;
    kept.travelled_m = keyframes_.at(ids[k - 1]).travelled_m +
                       (corrected.translation() - closure.correction.chain[k - 1].translation()).norm();
    if (moved) closure.moved.emplace_back(ids[k], corrected);
  }
  return closure;
}

void LoopCloser::set_pose(std::uint64_t id, const Eigen::Isometry3d& T_WS) {
  const auto it = keyframes_.find(id);
  if (it != keyframes_.end()) it->second.T_WS = T_WS;
}

std::optional<Eigen::Isometry3d> LoopCloser::pose(std::uint64_t id) const {
  const auto it = keyframes_.find(id);
  if (it == keyframes_.end()) return std::nullopt;
  return it->second.T_WS;
}

}  // namespace canopy::estimator::slam
