#include "canopy/estimator/slam/slam_backend.hpp"

#include <cmath>
#include <iterator>
#include <set>
#include <utility>

#include "canopy/estimator/vio/so3.hpp"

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

std::set<std::uint64_t> SlamBackend::move_window(vio::VisualInertialOdometry& vio, vio::VioUpdate& update,
                                                 const Eigen::Isometry3d& T_WnewW) {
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
  return in_window;
}

void SlamBackend::move_past_keyframe(std::uint64_t id, const Eigen::Isometry3d& T_WS,
                                     vio::VioUpdate& update) {
  vio::VioState& past = keyframes_.at(id);
  past.velocity_W = T_WS.linear() * past.T_WS.linear().transpose() * past.velocity_W;
  past.T_WS = T_WS;
  closer_.set_pose(id, T_WS);
  update.changed.push_back(past);
}

void SlamBackend::record_odometry(const vio::VioUpdate& update) {
  std::map<std::uint64_t, const vio::VioState*> estimated;
  for (const vio::VioState& s : update.changed) {
    if (s.keyframe) estimated[s.id] = &s;
  }
  for (const auto& [id, s] : estimated) {
    const auto later = keyframes_.find(id);
    if (later == keyframes_.begin()) continue;
    const auto earlier = std::prev(later);
    const auto together = estimated.find(earlier->first);
    if (together == estimated.end() && odometry_.contains(id)) continue;
    const Eigen::Isometry3d& T_WA =
        together != estimated.end() ? together->second->T_WS : earlier->second.T_WS;
    odometry_[id] = {earlier->first, id, T_WA.inverse() * s->T_WS};
  }
}

std::optional<LoopClosure> SlamBackend::process(vio::VisualInertialOdometry& vio, vio::VioUpdate& update,
                                                std::optional<LoopClosingTimings>* timings) {
  for (const vio::VioState& s : update.changed) {
    if (!s.keyframe) continue;
    keyframes_[s.id] = s;
    closer_.set_pose(s.id, s.T_WS);
  }
  record_odometry(update);
  // A keyframe of a lost frame has no pose worth keeping as a place.
  if (update.keyframe_keypoints.empty() || update.status != vio::TrackingStatus::kTracking)
    return std::nullopt;
  const vio::VioState& latest = update.latest;
  std::optional<LoopClosure> closure = closer_.add_keyframe(
      {latest.id, static_cast<double>(latest.stamp_ns) * 1e-9, latest.T_WS, update.keyframe_keypoints});
  if (timings != nullptr) *timings = closer_.last_timings();
  if (!closure || !closure->accepted()) return closure;

  // The window follows its newest keyframe rigidly: what it knows of itself holds.
  const std::set<std::uint64_t> in_window =
      move_window(vio, update, *closer_.pose(latest.id) * latest.T_WS.inverse());
  for (const auto& [id, T_WS] : closure->moved) {
    if (!in_window.contains(id)) move_past_keyframe(id, T_WS, update);
  }
  update.covisibility.push_back(
      {closure->revisited, closure->current, static_cast<std::uint32_t>(closure->verification.inliers)});
  loops_.push_back({closure->revisited, closure->current, closure->T_SrevisitedScurrent,
                    closure->verification.position_sigma_m, closure->verification.yaw_sigma_rad, true});
  return closure;
}

std::optional<BackgroundSolve> SlamBackend::take_pose_graph() {
  if (loops_.size() == loops_taken_) return std::nullopt;
  loops_taken_ = loops_.size();
  BackgroundSolve solve;
  solve.loops = loops_.size();
  for (const auto& [id, s] : keyframes_) solve.graph.nodes.push_back({id, s.T_WS});
  for (const auto& [id, edge] : odometry_) solve.graph.edges.push_back(edge);
  solve.graph.edges.insert(solve.graph.edges.end(), loops_.begin(), loops_.end());
  return solve;
}

MergeReport SlamBackend::merge(const BackgroundSolve& solve, const PoseGraphSolution& solution,
                               vio::VisualInertialOdometry& vio, vio::VioUpdate& update) {
  MergeReport report;
  if (!solution.accepted) {
    report.why_not = solution.refusal;
    std::erase_if(loops_, [&](const PoseGraphEdge& e) {
      return e.from == solution.worst_loop_from && e.to == solution.worst_loop_to;
    });
    loops_taken_ = std::min(loops_taken_, loops_.size());
    return report;
  }
  if (solve.loops != loops_.size()) {
    report.why_not = "superseded by a later loop";
    return report;
  }
  if (solve.graph.nodes.empty()) return report;
  // The window follows the newest keyframe of the graph rigidly, as after a loop.
  const Eigen::Isometry3d T_WnewW = solution.T_WS.back() * solve.graph.nodes.back().T_WS.inverse();
  report.newest_moved_m = T_WnewW.translation().norm();
  report.newest_turned_deg = vio::log_so3(T_WnewW.linear()).norm() * 180 / M_PI;
  const std::set<std::uint64_t> in_window = move_window(vio, update, T_WnewW);
  report.moved = in_window.size();
  for (std::size_t k = 0; k < solve.graph.nodes.size(); ++k) {
    const std::uint64_t id = solve.graph.nodes[k].id;
    if (in_window.contains(id)) continue;
    if (!closer_.options().moved(keyframes_.at(id).T_WS, solution.T_WS[k])) continue;
    move_past_keyframe(id, solution.T_WS[k], update);
    ++report.moved;
  }
  report.merged = true;
  return report;
}

}  // namespace canopy::estimator::slam
