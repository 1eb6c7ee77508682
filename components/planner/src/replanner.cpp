#include "canopy/planner/replanner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

namespace canopy::planner {

namespace {

constexpr double kNsPerS = 1e9;
// A trajectory whose end lies farther than this from its target no longer gets there.
constexpr double kAtTargetM = 0.25;
// A moving vehicle's lead (see step) is at least this long.
constexpr double kShortestLeadM = 0.3;
// The least detour a sub-goal is allowed before it counts as round the side.
constexpr double kShortestDetourM = 2.0;
// A metre flown through known space to a sub-goal costs as much as this much of the way
// on through unknown space, which the vehicle flies slower, replanning as it sees.
constexpr double kKnownWayCost = 0.75;
// A vehicle whose yaw is this close to the goal's bearing looks at it (see creep in step).
constexpr double kLookingAtGoalRad = 0.1;
// Sample spacing of the look from a sub-goal on towards the goal.
constexpr double kMarchStepM = 0.1;

double seconds(std::int64_t ns) { return static_cast<double>(ns) / kNsPerS; }

// When the trajectory passes closest to `point` (where its moves not re-checked end).
double time_at(const std::vector<TrajectoryState>& states, const Eigen::Vector3d& point) {
  double best_t = 0, best = std::numeric_limits<double>::infinity();
  for (const TrajectoryState& s : states) {
    const double d = (s.position - point).squaredNorm();
    if (d < best) {
      best = d;
      best_t = s.t;
    }
    if (d > best + 1.0) break;  // past it
  }
  return best_t;
}

// `path` flown from `speed` along its first segment, braking to rest at that segment's
// end at `deceleration` (harder than the trajectory's own), then on from rest as usual;
// the heading turns towards `look_towards` throughout.
std::vector<TrajectoryState> braked_then_on(const std::vector<Eigen::Vector3d>& path, double speed,
                                            double yaw, double deceleration, const TrajectoryOptions& options,
                                            const CurveValid& curve_valid,
                                            const Eigen::Vector3d& look_towards) {
  TrajectoryOptions braking = options;
  braking.a_max = options.a_max * deceleration / straight_line_deceleration(options);
  std::vector<TrajectoryState> states =
      make_trajectory({path[0], path[1]}, speed, yaw, braking, curve_valid, look_towards);
  if (path.size() < 3) return states;
  const std::vector<TrajectoryState> on = make_trajectory(
      {path.begin() + 1, path.end()}, 0, states.back().yaw, options, curve_valid, look_towards);
  const double stop_t = states.back().t;
  for (auto s = on.begin() + 1; s != on.end(); ++s) {
    states.push_back(*s);
    states.back().t += stop_t;
  }
  return states;
}

}  // namespace

bool ReplannerOptions::IsValid(std::string* error) const {
  if (!space.IsValid(error) || !path.IsValid(error) || !trajectory.IsValid(error)) return false;
  const auto fail = [error](const char* what, auto value) {
    return invalid(error, "ReplannerOptions: ", what, ", got ", value);
  };
  if (max_covisibility_edges < 0) return fail("max_covisibility_edges must be >= 0", max_covisibility_edges);
  if (!(replan_period_s > 0)) return fail("replan_period_s must be > 0", replan_period_s);
  if (!(retry_period_s > 0)) return fail("retry_period_s must be > 0", retry_period_s);
  if (!(subgoal_remaining_s >= 0)) return fail("subgoal_remaining_s must be >= 0", subgoal_remaining_s);
  if (!(min_progress_m >= 0)) return fail("min_progress_m must be >= 0", min_progress_m);
  if (!(improvement_fraction >= 0 && improvement_fraction < 1))
    return fail("improvement_fraction must be in [0, 1)", improvement_fraction);
  if (subgoal_attempts < 1) return fail("subgoal_attempts must be >= 1", subgoal_attempts);
  if (!(subgoal_lattice_m > 0)) return fail("subgoal_lattice_m must be > 0", subgoal_lattice_m);
  if (!(subgoal_radius_m > 0)) return fail("subgoal_radius_m must be > 0", subgoal_radius_m);
  if (!(subgoal_detour_fraction >= 0))
    return fail("subgoal_detour_fraction must be >= 0", subgoal_detour_fraction);
  if (!(turn_rate_rad_s > 0)) return fail("turn_rate_rad_s must be > 0", turn_rate_rad_s);
  if (!(escape_radius_m >= 0)) return fail("escape_radius_m must be >= 0", escape_radius_m);
  if (!(look_ahead_m >= 0)) return fail("look_ahead_m must be >= 0", look_ahead_m);
  if (!(emergency_deceleration_mps2 >= straight_line_deceleration(trajectory)))
    return fail("emergency_deceleration_mps2 must be >= the trajectory's braking (0.98 a_max)",
                emergency_deceleration_mps2);
  return true;
}

TrajectoryState PlannedTrajectory::at(std::int64_t time_ns) const {
  const double t = seconds(time_ns - start_ns);
  if (states.empty()) return {};
  if (t <= states.front().t) return states.front();
  if (t >= states.back().t) return states.back();
  const auto next = std::upper_bound(states.begin(), states.end(), t,
                                     [](double value, const TrajectoryState& s) { return value < s.t; });
  const TrajectoryState& a = *(next - 1);
  const TrajectoryState& b = *next;
  const double f = (t - a.t) / (b.t - a.t);
  TrajectoryState s;
  s.t = t;
  s.position = a.position + f * (b.position - a.position);
  s.velocity = a.velocity + f * (b.velocity - a.velocity);
  s.acceleration = a.acceleration + f * (b.acceleration - a.acceleration);
  s.yaw = a.yaw + f * std::remainder(b.yaw - a.yaw, 2 * M_PI);
  return s;
}

double PlannedTrajectory::remaining_s(std::int64_t time_ns) const {
  return states.empty() ? 0.0 : std::max(0.0, states.back().t - seconds(time_ns - start_ns));
}

Replanner::Replanner(const ReplannerOptions& options) : options_(options), space_(options.space) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
}

void Replanner::set_goal(const Eigen::Vector3d& goal_W, const std::optional<Eigen::Vector3d>& onward_W) {
  if (!goal_ || (*goal_ - goal_W).norm() > 1e-6) goal_changed_ = true;
  goal_ = goal_W;
  onward_.reset();
  if (onward_W && onward_W->allFinite() && onward_W->head<2>().norm() > 1e-6)
    onward_ = Eigen::Vector3d(onward_W->x(), onward_W->y(), 0).normalized();
}

Eigen::Vector3d Replanner::look_point(const Eigen::Vector3d& from) const {
  if (!onward_) return *goal_;
  // Slides from the goal (look_ahead_m before it) to look_ahead_m past it (at it).
  const double past = std::max(0.0, options_.look_ahead_m - (*goal_ - from).norm());
  return *goal_ + past * *onward_;
}

bool Replanner::set_anchored(std::uint64_t plan_id, std::vector<TrajectoryState> states) {
  if (!trajectory_ || trajectory_->holding || trajectory_->plan_id != plan_id ||
      states.size() != trajectory_->states.size())
    return false;
  trajectory_->states = std::move(states);  // the target stays: the goal has not moved
  return true;
}

void Replanner::select_subset() {
  if (!current_keyframe_ || !graph_.contains(*current_keyframe_)) return;  // all submaps until keyframes come
  const std::set<std::uint64_t> keyframes =
      graph_.within(*current_keyframe_, options_.max_covisibility_edges);
  space_.select(submaps_hosting(space_.anchors(), keyframes));
  subset_keyframes_.assign(keyframes.begin(), keyframes.end());
}

bool Replanner::trajectory_valid(std::int64_t now_ns) const {
  if (!trajectory_ || trajectory_->holding) return true;
  const double t = seconds(now_ns - trajectory_->start_ns);
  Eigen::Vector3d previous = trajectory_->at(now_ns).position;
  for (const TrajectoryState& s : trajectory_->states) {
    if (s.t <= std::max(t, trajectory_->escape_until_s)) {
      if (s.t > t) previous = s.position;  // the escape: valid when planned, as the vehicle saw it
      continue;
    }
    if (!space_.segment_valid(previous, s.position)) return false;
    previous = s.position;
  }
  return true;
}

bool Replanner::rechecks_trajectory() const {
  if (!trajectory_) return false;
  switch (options_.revalidate) {
    case Revalidation::always:
      return true;
    case Revalidation::not_after_corrections:
      return believed_plan_ != trajectory_->plan_id;
    case Revalidation::never:
      return false;
  }
  return true;
}

void Replanner::set_submap_pose(std::uint64_t id, const Eigen::Isometry3d& T_WK) {
  if (space_.set_pose(id, T_WK) && options_.revalidate == Revalidation::not_after_corrections && trajectory_)
    believed_plan_ = trajectory_->plan_id;
}

ReplanReason Replanner::reason(std::int64_t now_ns) const {
  if (goal_changed_) return ReplanReason::new_goal;
  if (rechecks_trajectory() && !trajectory_valid(now_ns)) return ReplanReason::invalid;
  // An attempt that had no map at all (at take-off) is retried as soon as there is one.
  if (failed_ || !trajectory_ || trajectory_->holding)
    return seconds(now_ns - last_attempt_ns_) >= options_.retry_period_s ||
                   (attempted_without_map_ && !space_.selected().empty())
               ? ReplanReason::retry
               : ReplanReason::none;
  // The continuation is planned before the trajectory starts braking to rest at its
  // end, so that the vehicle flies on into the next plan; after a failed attempt, once
  // per retry period.
  const double braking_s =
      trajectory_->at(now_ns).velocity.norm() / straight_line_deceleration(options_.trajectory);
  if (trajectory_->remaining_s(now_ns) <= options_.subgoal_remaining_s + braking_s &&
      seconds(now_ns - last_attempt_ns_) >= options_.retry_period_s) {
    if (trajectory_->to_subgoal) return ReplanReason::subgoal_reached;
    if ((trajectory_->states.back().position - trajectory_->target).norm() > kAtTargetM)
      return ReplanReason::end_moved;
  }
  // Since the last attempt, not the last accepted plan: a rejected periodic plan waits
  // its period too.
  if (seconds(now_ns - last_attempt_ns_) >= options_.replan_period_s) return ReplanReason::periodic;
  return ReplanReason::none;
}

// Whether going on from `p` straight towards the goal leads into unobserved space
// rather than into a seen obstacle: through what is seen free, then the first point that
// is not.
bool Replanner::leads_into_unobserved(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d to_goal = *goal_ - p;
  const double distance = std::min(to_goal.norm(), options_.subgoal_radius_m);
  for (double d = kMarchStepM; d < distance; d += kMarchStepM) {
    const Eigen::Vector3d q = p + d * to_goal.normalized();
    if (space_.seen_blocked(q)) return false;
    if (!space_.point_valid(q)) return true;
  }
  return true;
}

// Appends to `targets` the reachable points closest to the goal that bring the vehicle
// at least min_progress_m closer (half the distance left, when that is less: a goal that
// drift put next to a trunk is still approached), at least 1 m apart from each other and from what
// `targets` holds — those that explore towards the goal first (see the header) — used
// when the goal is unknown, or the plan to it fails.
void Replanner::add_subgoals(const Eigen::Vector3d& start, double least_progress_m,
                             std::vector<Target>& targets) const {
  const ReachabilityFlood flood =
      flood_reachable(space_, start,
                      {options_.subgoal_lattice_m, options_.subgoal_radius_m, options_.path.altitude_min_m,
                       options_.path.altitude_max_m});
  std::vector<std::size_t> candidates;
  const double start_distance = (start - *goal_).norm();
  for (std::size_t i = 0; i < flood.points.size(); ++i) {
    if ((flood.points[i] - *goal_).norm() <= start_distance - least_progress_m) candidates.push_back(i);
  }
  std::sort(candidates.begin(), candidates.end(), [&](std::size_t a, std::size_t b) {
    return (flood.points[a] - *goal_).squaredNorm() < (flood.points[b] - *goal_).squaredNorm();
  });
  // The lattice path is 6-connected: up to √3 times longer than a straight way, which
  // the allowance (at least kShortestDetourM) leaves room for.
  const double allowance = std::max(kShortestDetourM, options_.subgoal_detour_fraction * start_distance);
  auto detour = [&](std::size_t i) {
    return flood.path_length_m[i] + (flood.points[i] - *goal_).norm() - start_distance;
  };
  auto explores = [&](std::size_t i) {
    return detour(i) <= allowance && leads_into_unobserved(flood.points[i]);
  };
  // Those that explore are tried by the time they take, in metres of unknown space: the
  // distance on to the goal plus the way there at kKnownWayCost (the known point nearest
  // the goal may lie at the end of a long way round, a lawnmower's previous lane, within
  // the allowance when the goal is far; the way round there and back is not worth it).
  auto cost = [&](std::size_t i) {
    return (flood.points[i] - *goal_).norm() + kKnownWayCost * flood.path_length_m[i];
  };
  std::vector<std::size_t> by_cost = candidates;
  std::stable_sort(by_cost.begin(), by_cost.end(),
                   [&](std::size_t a, std::size_t b) { return cost(a) < cost(b); });
  // Up to subgoal_attempts of each kind: when every exploring one fails, the closest.
  for (const bool exploring_only : {true, false}) {
    const std::size_t wanted = targets.size() + static_cast<std::size_t>(options_.subgoal_attempts);
    for (const std::size_t c : exploring_only ? by_cost : candidates) {
      if (targets.size() == wanted) break;
      const Eigen::Vector3d& p = flood.points[c];
      const bool apart = std::all_of(targets.begin(), targets.end(),
                                     [&](const Target& t) { return (p - t.position).norm() >= 1.0; });
      if (apart && (!exploring_only || explores(c))) targets.push_back({p, flood.path_to(c)});
    }
  }
}

bool Replanner::accept(const PlannedTrajectory& candidate, ReplanReason why, std::int64_t now_ns) const {
  if (why != ReplanReason::periodic || !trajectory_ || trajectory_->holding) return true;
  const double closer = (trajectory_->target - *goal_).norm() - (candidate.target - *goal_).norm();
  if (trajectory_->to_subgoal && closer > 0.5) return true;
  return candidate.states.back().t < (1 - options_.improvement_fraction) * trajectory_->remaining_s(now_ns);
}

PlannedTrajectory Replanner::hold(std::int64_t now_ns, std::vector<TrajectoryState> states, bool to_subgoal) {
  PlannedTrajectory held;
  held.plan_id = next_plan_id_++;
  held.start_ns = now_ns;
  held.keyframes = subset_keyframes_;
  held.states = std::move(states);
  held.target = held.states.back().position;
  held.to_subgoal = to_subgoal;
  held.holding = true;
  return held;
}

std::optional<PlanningReport> Replanner::step(std::int64_t now_ns, const Eigen::Vector3d& position,
                                              const Eigen::Vector3d& velocity, double yaw) {
  if (!goal_) return std::nullopt;
  select_subset();
  space_.set_vehicle(position);
  PlanningReport report;
  report.reason = reason(now_ns);
  if (report.reason == ReplanReason::none) return std::nullopt;
  report.submaps_in_subset = space_.selected().size();
  attempted_without_map_ = report.submaps_in_subset == 0;
  goal_changed_ = false;
  last_attempt_ns_ = now_ns;

  // Continue from where the reference is now, so that the new trajectory joins the old one.
  Eigen::Vector3d start = position, start_velocity = velocity;
  double start_yaw = yaw;
  if (trajectory_ && !trajectory_->holding) {
    const TrajectoryState now = trajectory_->at(now_ns);
    if (space_.point_valid(now.position)) {
      start = now.position;
      start_velocity = now.velocity;
      start_yaw = now.yaw;
    }
  }
  if ((start - *goal_).norm() < 1e-3) return std::nullopt;  // there already; the mission decides what next

  // A moving vehicle keeps its direction for its braking distance before the new path
  // begins, so the reference starts at the vehicle's velocity even when the new path
  // turns back. Where that stretch is not all valid (an obstacle, or an older submap,
  // appeared closer than the braking distance), the vehicle brakes harder than a_max,
  // just enough to stop within the valid part, at most at the emergency deceleration
  // the controller can still fly. Beyond that its momentum carries it on anyway: a
  // reference that stopped shorter would ask for more than the vehicle can, it would
  // overshoot and then chase a plan that starts behind it. So the stretch is flown as
  // braking dictates, not re-checked, and the plan starts at its end.
  const double speed = start_velocity.norm();
  std::optional<Eigen::Vector3d> lead;
  bool lead_blocked = false;
  double lead_deceleration = straight_line_deceleration(options_.trajectory);
  if (speed > 1.0) {  // slower, the velocity step of a turning path is small
    const Eigen::Vector3d heading = start_velocity / speed;
    const double braking = std::max(kShortestLeadM, speed * speed / (2 * lead_deceleration));
    double valid_fraction = 1;
    lead_blocked = !space_.segment_valid(start, start + braking * heading, &valid_fraction);
    double length = braking;
    if (lead_blocked) {
      const double hardest =
          std::max(kShortestLeadM, speed * speed / (2 * options_.emergency_deceleration_mps2));
      length = std::clamp(valid_fraction * braking, hardest, braking);
      lead_deceleration = std::max(lead_deceleration, speed * speed / (2 * length));
    }
    lead = start + length * heading;
  }
  // A blocked start (see escape_point): plan from the nearest valid point instead.
  std::optional<Eigen::Vector3d> escape;
  if (!space_.point_valid(lead.value_or(start)))
    escape = space_.escape_point(lead.value_or(start), options_.escape_radius_m);
  const Eigen::Vector3d plan_start = escape.value_or(lead.value_or(start));
  const double goal_yaw = yaw_of(*goal_ - position, yaw);
  const bool creep = !lead && std::abs(std::remainder(goal_yaw - yaw, 2 * M_PI)) < kLookingAtGoalRad;
  const double least_progress = creep ? options_.subgoal_lattice_m
                                      : std::min(options_.min_progress_m, 0.5 * (plan_start - *goal_).norm());
  // The goal when it is known free; sub-goals only when it is not, or its plan fails
  // (the reachability flood is the expensive part).
  std::vector<Target> candidates;
  if (space_.point_valid(*goal_)) candidates.push_back({*goal_, {}});
  bool subgoals_added = false;
  for (std::size_t k = 0;; ++k) {
    if (k == candidates.size() && !subgoals_added) {
      add_subgoals(plan_start, least_progress, candidates);
      subgoals_added = true;
    }
    if (k == candidates.size()) break;
    const Eigen::Vector3d target = candidates[k].position;
    ++report.attempts;
    PathResult path = plan_path(space_, plan_start, target, options_.path);
    if (path.outcome == PlanOutcome::no_solution && !candidates[k].lattice_path.empty()) {
      const double sampling_ms = path.total_ms;
      path = shortened_path(space_, candidates[k].lattice_path);
      path.total_ms += sampling_ms;
    }
    report.planning_ms += path.total_ms;
    report.outcome = path.outcome;
    if (!path.ok()) continue;
    if (escape && lead) path.path.insert(path.path.begin(), *lead);
    if (escape || lead) path.path.insert(path.path.begin(), start);
    const CurveValid curve_valid = [this](const auto& a, const auto& b) {
      return space_.segment_valid(a, b);
    };
    const Eigen::Vector3d look = look_point(plan_start);
    PlannedTrajectory candidate;
    candidate.plan_id = next_plan_id_;
    candidate.start_ns = now_ns;
    candidate.keyframes = subset_keyframes_;
    if (lead_deceleration > straight_line_deceleration(options_.trajectory)) {
      candidate.states = braked_then_on(path.path, speed, start_yaw, lead_deceleration, options_.trajectory,
                                        curve_valid, look);
    } else {
      const Eigen::Vector3d direction = (path.path[1] - path.path[0]).normalized();
      candidate.states = make_trajectory(path.path, std::max(0.0, start_velocity.dot(direction)), start_yaw,
                                         options_.trajectory, curve_valid, look);
    }
    candidate.target = target;
    candidate.to_subgoal = target != *goal_;
    // The moves that were not valid when planned are not re-checked while flown.
    if (escape || lead_blocked) candidate.escape_until_s = time_at(candidate.states, plan_start);
    report.first_solution_ms = path.first_solution_ms;
    report.length_m = path.length_m;
    report.to_subgoal = candidate.to_subgoal;
    failed_ = false;
    if (!accept(candidate, report.reason, now_ns)) return report;
    ++next_plan_id_;
    report.accepted = true;
    trajectory_ = std::move(candidate);
    return report;
  }

  // Nothing better: a trajectory still under way and valid is flown on (braking to rest
  // at its end is no safer done now, and a hover would stop the vehicle at once); only an
  // invalid one makes it hold. A new goal not planned yet is retried meanwhile.
  const bool under_way = trajectory_ && !trajectory_->holding && trajectory_->remaining_s(now_ns) > 0;
  const bool continuation = report.reason == ReplanReason::periodic ||
                            report.reason == ReplanReason::subgoal_reached ||
                            report.reason == ReplanReason::end_moved;
  if (under_way && (!rechecks_trajectory() || trajectory_valid(now_ns))) {
    failed_ = !continuation;
    return report;
  }
  failed_ = true;
  report.accepted = true;
  if (candidates.empty()) {
    // Nothing known brings the vehicle closer: look towards the goal from where it is.
    report.turned_to_look = true;
    trajectory_ = hold(
        now_ns, turn_in_place(position, yaw, goal_yaw, options_.turn_rate_rad_s, options_.trajectory.dt_s),
        true);
  } else {
    trajectory_ = hold(now_ns, turn_in_place(position, yaw, yaw, 1.0, options_.trajectory.dt_s), false);
  }
  return report;
}

}  // namespace canopy::planner
