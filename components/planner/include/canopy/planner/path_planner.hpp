// Geometric path planning over the submap space with OMPL (RealVectorStateSpace(3),
// path length objective): the paper's Informed RRT* by default, any OMPL planner of
// `available_planners()` by name. States are checked with SubmapSpace::point_valid and
// motions with SubmapSpace::segment_valid, whose sample spacing is in metres — OMPL's
// default resolution is a fraction of the space's extent and would skip thin trunks.
// OMPL stays in the implementation.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "canopy/planner/submap_space.hpp"

namespace canopy::planner {

struct PathPlannerOptions {
  std::string planner = "InformedRRTstar";
  double time_limit_s = 0.5;
  // > 0: stop after this many termination checks (about one per planner iteration)
  // instead of after time_limit_s, so that seeded runs plan identically; ten times
  // time_limit_s stays a safety limit.
  int iterations = 0;
  double range_m = 0;  // longest tree extension (0: OMPL's default, a fifth of the space's extent)
  // > 0: stop as soon as a path at most this fraction longer than the straight line (the
  // shortest any path can be) is found: optimising on cannot gain more than that.
  double near_straight_fraction = 0.02;
  bool simplify = true;
  double altitude_min_m = 0.5;  // planning bounds in z of W (under the canopy, above the ground)
  double altitude_max_m = 4.0;
  double goal_tolerance_m = 0.05;
  bool IsValid(std::string* error) const;
  template <class Visit>
  void visit_fields(Visit&& visit);
};

const std::vector<std::string>& available_planners();

template <class Visit>
void PathPlannerOptions::visit_fields(Visit&& visit) {
  visit(field("planner", planner, "OMPL geometric planner", Bounds::one_of(available_planners())));
  visit(field("time_limit_s", time_limit_s, "planning time per attempt [s]", Bounds::range(1e-3, 60)));
  visit(field("iterations", iterations,
              "> 0: stop after this many planner iterations instead (deterministic runs)",
              Bounds::range(0, 100000000)));
  visit(field("range_m", range_m, "longest tree extension [m] (0: OMPL's default)", Bounds::at_least(0)));
  visit(field("near_straight_fraction", near_straight_fraction,
              "> 0: stop once a path at most this much longer than the straight line is found",
              Bounds::range(0, 10)));
  visit(field("simplify", simplify, "shorten and smooth the path (OMPL's PathSimplifier)"));
  visit(field("altitude.min_m", altitude_min_m, "lowest planned altitude in W [m]"));
  visit(field("altitude.max_m", altitude_max_m, "highest planned altitude in W [m]"));
  visit(field("goal_tolerance_m", goal_tolerance_m, "a path ends this close to its target [m]",
              Bounds::range(1e-4, 10)));
}

// In logs and PlannerStatus.outcome: what happened, in words.
enum class PlanOutcome { solved, invalid_start, invalid_goal, no_solution, empty_map };
constexpr std::array<EnumName<PlanOutcome>, 5> enum_names(PlanOutcome) {
  return {{{PlanOutcome::solved, "solved"},
           {PlanOutcome::invalid_start, "start not in known free space"},
           {PlanOutcome::invalid_goal, "goal not in known free space"},
           {PlanOutcome::no_solution, "no solution within the planning limit"},
           {PlanOutcome::empty_map, "no submap to plan in"}}};
}

struct PathResult {
  PlanOutcome outcome = PlanOutcome::no_solution;
  std::vector<Eigen::Vector3d> path;  // start … goal, every segment valid
  double first_solution_ms = 0;       // wall time to the first exact solution
  double total_ms = 0;
  double length_m = 0;
  bool ok() const { return outcome == PlanOutcome::solved; }
};

// Seeds OMPL's random numbers; effective once per process, before the first plan.
void seed_planning(std::uint32_t seed);

PathResult plan_path(const SubmapSpace& space, const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                     const PathPlannerOptions& options);

// A chain of points (e.g. lattice points of a flood, start first) shortened greedily:
// from each point, straight on to the farthest later point the segment to which is
// valid. Solved only when every link of the chain is valid at the fine resolution, so
// the result is too; no_solution otherwise. Deterministic, and complete where a
// sampling planner's budget is not (long narrow corridors).
PathResult shortened_path(const SubmapSpace& space, const std::vector<Eigen::Vector3d>& chain);

double path_length(const std::vector<Eigen::Vector3d>& path);

}  // namespace canopy::planner
