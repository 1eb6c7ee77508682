#include "canopy/estimator/slam/slam_backend.hpp"

#include <set>
#include <utility>

namespace canopy::estimator::slam {

namespace {

void move_state(vio::VioState& state, const Eigen::Isometry3d& T_WnewW) {
  state.T_WS = T_WnewW * state.T_WS;
  state.velocity_W = T_WnewW.linear() * state.velocity_W;
}

}  // namespace

SlamBackend::SlamBackend(const LoopCloserOptions& options, Vocabulary vocabulary,
                         const vio::StereoCamera& camera, const Eigen::Isometry3d& T_SC)
    : closer_(options, std::move(vocabulary), camera, T_SC) {}

std::optional<LoopClosure> SlamBackend::process(vio::VisualInertialOdometry& vio, vio::VioUpdate& update,
                                                std::optional<LoopClosingTimings>* timings) {
  for (const vio::VioState& s : update.changed) {
    if (!s.keyframe) continue;
    keyframes_[s.id] = s;
    closer_.set_pose(s.id, s.T_WS);
  }
  // A keyframe of a lost frame has no pose worth keeping as a place.
  if (update.keyframe_keypoints.empty() || update.status != vio::TrackingStatus::kTracking)
    return std::nullopt;
  const vio::VioState& latest = update.latest;
  std::optional<LoopClosure> closure = closer_.add_keyframe(
      {latest.id, static_cast<double>(latest.stamp_ns) * 1e-9, latest.T_WS, update.keyframe_keypoints});
  if (timings != nullptr) *timings = closer_.last_timings();
  if (!closure || !closure->accepted()) return closure;

  // The window follows its newest keyframe rigidly: what it knows of itself holds.
  const Eigen::Isometry3d T_WnewW = *closer_.pose(latest.id) * latest.T_WS.inverse();
  vio.move_window(T_WnewW);
  move_state(update.latest, T_WnewW);
  std::set<std::uint64_t> in_window;
  for (vio::VioState& s : update.changed) {
    move_state(s, T_WnewW);
    in_window.insert(s.id);
    if (!s.keyframe) continue;
    keyframes_[s.id] = s;
    closer_.set_pose(s.id, s.T_WS);
  }
  for (const auto& [id, T_WS] : closure->moved) {
    if (in_window.contains(id)) continue;
    vio::VioState& past = keyframes_.at(id);
    past.velocity_W = T_WS.linear() * past.T_WS.linear().transpose() * past.velocity_W;
    past.T_WS = T_WS;
    update.changed.push_back(past);
  }
  update.covisibility.push_back(
      {closure->revisited, closure->current, static_cast<std::uint32_t>(closure->verification.inliers)});
  return closure;
}

}  // namespace canopy::estimator::slam
