// When and what to plan (the paper's Section III-F, DESIGN.md §4): keeps the current
// trajectory unless there is a reason to replan —
//   new_goal         the mission sent a different goal;
//   invalid          the rest of the current trajectory is no longer valid in the latest map;
//   subgoal_reached  the trajectory ends at a sub-goal and little of it is left before
//                    it brakes to rest there (the vehicle flies on into the next plan);
//   end_moved        anchoring moved the trajectory's end away from its goal, and little
//                    of it is left (as for a sub-goal);
//   periodic         replan_period_s after the last attempt, accepted only when it gets
//                    closer or faster;
//   retry            the last attempt found nothing (the vehicle hovers meanwhile), after
//                    retry_period_s, or at once when one without any submap (at
//                    take-off) is followed by the first.
// The map is the submap subset P of the current keyframe's covisibility neighbourhood.
// A goal outside known free space (or not reachable in it) is approached through the
// reachable known-free point closest to it — a sub-goal, replanned as the map grows.
// Reachable: a breadth-first flood over a lattice of valid points from the start
// (reachability_flood.hpp); when the sampling planner finds no path to a sub-goal
// within its budget, the flood's own lattice path there, shortened, is flown
// (shortened_path). Sub-goals that explore
// towards the goal come first: reached without a detour (the way there plus the
// distance on to the goal longer than the straight distance by at most
// subgoal_detour_fraction of it), and from where a straight look on towards the goal
// ends in unobserved space, not at a seen obstacle — known space far round the side,
// e.g. a lawnmower's previous lane, is no shorter way to the goal than unexplored space
// towards it; a known wall in front is a dead end. Among them, the one with the least
// distance left to the goal plus 0.75 of the way there comes first (unknown space is
// flown slower than known space, but a way round, even within the allowance, is not
// worth flying there and back).
// When no reachable point gets closer, the vehicle turns in place to look towards the
// goal; when it already looks there at rest, it creeps: a sub-goal one lattice step
// closer is enough (with stereo, a hovering vehicle facing open sky may know free space
// only from 1.6 m ahead, below its camera, out of reach of the vehicle zone; each creep
// shows the camera more). It never plans into unknown space. A moving vehicle's plan
// starts with its braking distance straight on (its momentum carries it there), so the
// reference starts at the vehicle's velocity, braking harder (up to
// emergency_deceleration_mps2) where something was seen inside it; what of that stretch
// is not valid is flown unchecked. When the start itself is not valid (after a
// correction, an older submap may put an obstacle next to the vehicle), the plan first
// moves to the nearest valid point within escape_radius_m (SubmapSpace::escape_point).
// The heading turns towards the goal (TrajectoryOptions::look_towards_max_rad), and from
// look_ahead_m before it towards the way on past it, when the goal says which way that is.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "canopy/planner/covisibility.hpp"
#include "canopy/planner/path_planner.hpp"
#include "canopy/planner/reachability_flood.hpp"
#include "canopy/planner/submap_space.hpp"
#include "canopy/planner/trajectory_generator.hpp"

namespace canopy::planner {

// Whether the rest of the trajectory is re-checked against the current submaps at every
// decision (and replaced when no longer free). Anything but `always` is for ablations:
// `not_after_corrections` believes a trajectory that a correction moved the submaps
// under (anchoring alone keeps it safe), `never` believes every trajectory until the next
// periodic plan.
enum class Revalidation { always, not_after_corrections, never };
constexpr std::array<EnumName<Revalidation>, 3> enum_names(Revalidation) {
  return {{{Revalidation::always, "always"},
           {Revalidation::not_after_corrections, "not_after_corrections"},
           {Revalidation::never, "never"}}};
}

struct ReplannerOptions {
  SubmapSpaceOptions space;
  PathPlannerOptions path;
  TrajectoryOptions trajectory;
  int max_covisibility_edges = 15;  // the paper's subset P
  double replan_period_s = 2.0;
  double retry_period_s = 0.5;
  // Replan a sub-goal trajectory this long before it brakes, so the next plan comes
  // before the vehicle slows (with 1.5 s it often braked at lane ends).
  double subgoal_remaining_s = 2.5;
  double min_progress_m = 1.0;           // a sub-goal must bring the vehicle this much closer (or half way)
  double improvement_fraction = 0.1;     // a periodic plan must be this much faster to replace
  int subgoal_attempts = 3;              // candidates tried of each kind (see above), at least 1 m apart
  double subgoal_lattice_m = 0.3;        // spacing of the reachability flood
  double subgoal_radius_m = 25.0;        // how far from the start the flood looks
  double subgoal_detour_fraction = 0.5;  // of the straight distance to the goal (at least 2 m)
  double turn_rate_rad_s = 1.0;          // when turning to look
  double escape_radius_m = 1.0;          // how far a blocked start may move to a valid point
  double look_ahead_m = 8.0;             // look round the corner at a goal from this far before it
  // How hard a moving vehicle brakes where its braking distance at the trajectory's a_max
  // is not all valid (something seen inside it): below the controller's tilt limit
  // (g·tan 25° = 4.6 m/s²), less a margin for tracking.
  double emergency_deceleration_mps2 = 4.0;
  Revalidation revalidate = Revalidation::always;
  bool IsValid(std::string* error) const;
  // The parameters of planner.informed_rrt: flat names, the parts' fields included.
  template <class Visit>
  void visit_fields(Visit&& visit) {
    space.visit_fields(visit);
    path.visit_fields(visit);
    trajectory.visit_fields(visit);
    visit(field("max_covisibility_edges", max_covisibility_edges, "subset P: keyframes this many edges away",
                Bounds::range(0, 100000)));
    visit(field("replan_period_s", replan_period_s, "try a better plan this often [s]",
                Bounds::range(0.01, 1e6)));
    visit(field("retry_period_s", retry_period_s, "after a failure, try again this often [s]",
                Bounds::range(0.01, 1e6)));
    visit(field("subgoal_remaining_s", subgoal_remaining_s,
                "replan a sub-goal trajectory this long before it brakes to rest [s]", Bounds::at_least(0)));
    visit(field("min_progress_m", min_progress_m, "a sub-goal must get this much closer to the goal [m]",
                Bounds::at_least(0)));
    visit(field("improvement_fraction", improvement_fraction,
                "a periodic plan must be this much faster to replace the current one",
                Bounds::range(0, 0.99)));
    visit(field("subgoal_attempts", subgoal_attempts, "sub-goal candidates tried of each kind, 1 m apart",
                Bounds::range(1, 100)));
    visit(field("subgoal_lattice_m", subgoal_lattice_m, "spacing of the reachability flood [m]",
                Bounds::range(0.05, 5)));
    visit(field("subgoal_radius_m", subgoal_radius_m, "how far from the start the flood looks [m]",
                Bounds::range(0.5, 1000)));
    visit(field("subgoal_detour_fraction", subgoal_detour_fraction,
                "sub-goals reached by a longer detour than this fraction of the distance to the goal are "
                "tried last",
                Bounds::at_least(0)));
    visit(field("turn_rate_rad_s", turn_rate_rad_s, "turning in place to look [rad/s]",
                Bounds::range(0.01, 20)));
    visit(field("look_ahead_m", look_ahead_m,
                "from this far before a goal, the heading turns towards the way on past it [m] (0: "
                "towards the goal)",
                Bounds::range(0, 100)));
    visit(field("escape_radius_m", escape_radius_m, "how far a blocked start may move to a valid point [m]",
                Bounds::range(0, 10)));
    visit(field("emergency_deceleration_mps2", emergency_deceleration_mps2,
                "braking when something is seen inside the braking distance [m/s^2] (>= the trajectory's "
                "braking, below the controller's tilt limit)",
                Bounds::range(0.01, 30)));
    visit(field("revalidate", revalidate,
                "re-check the trajectory against the current submaps: always, or for ablations "
                "not_after_corrections (anchoring alone keeps it safe) or never"));
  }
};

// In logs and PlannerStatus.reason: why a plan was made, in words.
enum class ReplanReason { none, new_goal, invalid, subgoal_reached, end_moved, periodic, retry };
constexpr std::array<EnumName<ReplanReason>, 7> enum_names(ReplanReason) {
  return {{{ReplanReason::none, "none"},
           {ReplanReason::new_goal, "new goal"},
           {ReplanReason::invalid, "trajectory no longer valid"},
           {ReplanReason::subgoal_reached, "sub-goal reached"},
           {ReplanReason::end_moved, "anchoring moved the end away from the goal"},
           {ReplanReason::periodic, "periodic"},
           {ReplanReason::retry, "retry"}}};
}

struct PlannedTrajectory {
  std::uint64_t plan_id = 0;
  std::int64_t start_ns = 0;  // time of t = 0
  std::vector<TrajectoryState> states;
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  // where it ends
  bool to_subgoal = false;
  bool holding = false;       // hover or turn in place: no path was found (or none needed)
  double escape_until_s = 0;  // t where the moves not valid when planned end (not re-checked)
  // K: the keyframes whose submaps (P) it was checked in, in id order; empty when the
  // estimator had sent none. Anchoring ties the trajectory to these.
  std::vector<std::uint64_t> keyframes;
  // Linear interpolation of the states at a time (the last state after the end).
  TrajectoryState at(std::int64_t time_ns) const;
  double remaining_s(std::int64_t time_ns) const;
};

struct PlanningReport {
  ReplanReason reason = ReplanReason::none;
  PlanOutcome outcome = PlanOutcome::no_solution;
  bool accepted = false;  // the new trajectory replaced the current one
  bool to_subgoal = false;
  bool turned_to_look = false;
  double planning_ms = 0;  // all attempts
  double first_solution_ms = 0;
  double length_m = 0;
  int attempts = 0;
  std::size_t submaps_in_subset = 0;
};

class Replanner {
 public:
  explicit Replanner(const ReplannerOptions& options);

  SubmapSpace& space() { return space_; }
  const SubmapSpace& space() const { return space_; }
  CovisibilityGraph& covisibility() { return graph_; }
  void set_current_keyframe(std::uint64_t id) { current_keyframe_ = id; }
  // `onward_W`: the horizontal direction the vehicle flies on in past the goal (the
  // goal pose's heading); over the last look_ahead_m before the goal the camera turns
  // towards the way on, so the corner is seen before it is reached.
  void set_goal(const Eigen::Vector3d& goal_W, const std::optional<Eigen::Vector3d>& onward_W = std::nullopt);
  // The current plan as trajectory anchoring moved it with the estimator's corrections
  // (what the vehicle flies). From then on its validity is checked, and the next plan
  // starts, on these states: the planned ones no longer agree with the corrected map or
  // with the vehicle's estimate after a loop closure. Ignored (false) unless `plan_id`
  // is the current plan's and the states are as many.
  bool set_anchored(std::uint64_t plan_id, std::vector<TrajectoryState> states);
  // A submap re-estimated by the estimator; see Revalidation for what a move changes.
  void set_submap_pose(std::uint64_t id, const Eigen::Isometry3d& T_WK);

  // One decision at `now_ns` for the vehicle's estimated state: nullopt when nothing
  // needed planning, else what was tried. The trajectory to fly is trajectory().
  std::optional<PlanningReport> step(std::int64_t now_ns, const Eigen::Vector3d& position,
                                     const Eigen::Vector3d& velocity, double yaw);
  const std::optional<PlannedTrajectory>& trajectory() const { return trajectory_; }
  // Whether the rest of the current trajectory from `now_ns` is valid in the current map.
  bool trajectory_valid(std::int64_t now_ns) const;

 private:
  void select_subset();
  ReplanReason reason(std::int64_t now_ns) const;
  bool rechecks_trajectory() const;
  // Where a plan may go: the goal, or a sub-goal with the flood's lattice path to it.
  struct Target {
    Eigen::Vector3d position;
    std::vector<Eigen::Vector3d> lattice_path;  // start … position; empty for the goal
  };
  // `least_progress_m`: how much closer to the goal than the start a sub-goal must be.
  void add_subgoals(const Eigen::Vector3d& start, double least_progress_m,
                    std::vector<Target>& targets) const;
  bool leads_into_unobserved(const Eigen::Vector3d& p) const;
  // Where the heading turns towards on a trajectory from `from` (see set_goal).
  Eigen::Vector3d look_point(const Eigen::Vector3d& from) const;
  bool accept(const PlannedTrajectory& candidate, ReplanReason why, std::int64_t now_ns) const;
  PlannedTrajectory hold(std::int64_t now_ns, std::vector<TrajectoryState> states, bool to_subgoal);

  ReplannerOptions options_;
  SubmapSpace space_;
  CovisibilityGraph graph_;
  std::optional<std::uint64_t> current_keyframe_;
  std::vector<std::uint64_t> subset_keyframes_;  // K of the latest select_subset
  std::optional<Eigen::Vector3d> goal_;
  std::optional<Eigen::Vector3d> onward_;  // unit, horizontal
  bool goal_changed_ = false;
  std::optional<PlannedTrajectory> trajectory_;
  std::int64_t last_attempt_ns_ = 0;
  bool failed_ = false;
  bool attempted_without_map_ = false;  // the last attempt had no submap in P
  std::uint64_t next_plan_id_ = 1;
  std::optional<std::uint64_t> believed_plan_;  // not re-checked (Revalidation::not_after_corrections)
};

}  // namespace canopy::planner
