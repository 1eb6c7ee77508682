#include "canopy/planner/path_planner.hpp"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/informedtrees/ABITstar.h>
#include <ompl/geometric/planners/informedtrees/AITstar.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/rrt/SORRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <chrono>
#include <functional>
#include <map>
#include <mutex>
#include <stdexcept>

namespace canopy::planner {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

using Factory = std::function<ob::PlannerPtr(const ob::SpaceInformationPtr&, double range)>;

template <typename Planner>
Factory with_range() {
  return [](const ob::SpaceInformationPtr& si, double range) -> ob::PlannerPtr {
    auto planner = std::make_shared<Planner>(si);
    if (range > 0) planner->setRange(range);
    return planner;
  };
}

template <typename Planner>
Factory plain() {
  return [](const ob::SpaceInformationPtr& si, double) -> ob::PlannerPtr {
    return std::make_shared<Planner>(si);
  };
}

const std::map<std::string, Factory>& factories() {
  static const std::map<std::string, Factory> table{
      {"InformedRRTstar", with_range<og::InformedRRTstar>()},
      {"RRTstar", with_range<og::RRTstar>()},
      {"SORRTstar", with_range<og::SORRTstar>()},
      {"RRTConnect", with_range<og::RRTConnect>()},
      {"RRT", with_range<og::RRT>()},
      {"BITstar",
       [](const ob::SpaceInformationPtr& si, double) -> ob::PlannerPtr {
         auto planner = std::make_shared<og::BITstar>(si);
         planner->setUseKNearest(false);  // the r-disc original; OMPL reserves the name for it
         return planner;
       }},
      {"ABITstar", plain<og::ABITstar>()},
      {"AITstar", plain<og::AITstar>()},
      {"PRMstar", plain<og::PRMstar>()},
      {"LazyPRMstar", plain<og::LazyPRMstar>()},
  };
  return table;
}

Eigen::Vector3d to_eigen(const ob::State* state) {
  const auto* v = state->as<ob::RealVectorStateSpace::StateType>();
  return {v->values[0], v->values[1], v->values[2]};
}

// Motions checked in metres along the segment by the submap space.
class SubmapMotionValidator final : public ob::MotionValidator {
 public:
  SubmapMotionValidator(const ob::SpaceInformationPtr& si, const SubmapSpace& space)
      : ob::MotionValidator(si), space_(space) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    if (space_.segment_valid(to_eigen(s1), to_eigen(s2))) return true;
    ++invalid_;
    return false;
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last) const override {
    double fraction = 1;
    if (space_.segment_valid(to_eigen(s1), to_eigen(s2), &fraction)) return true;
    ++invalid_;
    if (last.first != nullptr) si_->getStateSpace()->interpolate(s1, s2, fraction, last.first);
    last.second = fraction;
    return false;
  }

 private:
  const SubmapSpace& space_;
};

void set_state(ob::ScopedState<ob::RealVectorStateSpace>& state, const Eigen::Vector3d& p) {
  for (int a = 0; a < 3; ++a) state[a] = p[a];
}

void quiet_ompl() {
  static std::once_flag once;
  std::call_once(once, [] { ompl::msg::setLogLevel(ompl::msg::LOG_WARN); });  // no per-plan Info lines
}

double elapsed_ms(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

bool PathPlannerOptions::IsValid(std::string* error) const {
  if (!factories().contains(planner)) {
    std::string names;
    for (const auto& name : available_planners()) names += (names.empty() ? "" : ", ") + name;
    return invalid(error, "PathPlannerOptions: unknown planner '", planner, "' (available: ", names, ")");
  }
  if (!(time_limit_s > 0))
    return invalid(error, "PathPlannerOptions: time_limit_s must be > 0, got ", time_limit_s);
  if (iterations < 0) return invalid(error, "PathPlannerOptions: iterations must be >= 0, got ", iterations);
  if (!(range_m >= 0)) return invalid(error, "PathPlannerOptions: range_m must be >= 0, got ", range_m);
  if (!(near_straight_fraction >= 0))
    return invalid(error, "PathPlannerOptions: near_straight_fraction must be >= 0, got ",
                   near_straight_fraction);
  if (!(altitude_max_m > altitude_min_m))
    return invalid(error, "PathPlannerOptions: altitude_max_m must be > altitude_min_m, got ", altitude_max_m,
                   " and ", altitude_min_m);
  if (!(goal_tolerance_m > 0))
    return invalid(error, "PathPlannerOptions: goal_tolerance_m must be > 0, got ", goal_tolerance_m);
  return true;
}

const std::vector<std::string>& available_planners() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& [name, factory] : factories()) out.push_back(name);
    return out;
  }();
  return names;
}

void seed_planning(std::uint32_t seed) {
  quiet_ompl();
  static std::once_flag once;
  std::call_once(once, [seed] { ompl::RNG::setSeed(seed); });
}

double path_length(const std::vector<Eigen::Vector3d>& path) {
  double length = 0;
  for (std::size_t i = 1; i < path.size(); ++i) length += (path[i] - path[i - 1]).norm();
  return length;
}

PathResult plan_path(const SubmapSpace& space, const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                     const PathPlannerOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  quiet_ompl();
  const auto began = std::chrono::steady_clock::now();
  PathResult result;
  const auto box = space.bounds();
  if (!box) {
    result.outcome = PlanOutcome::empty_map;
    return result;
  }
  if (!space.point_valid(start)) {
    result.outcome = PlanOutcome::invalid_start;
    return result;
  }
  if (!space.point_valid(goal)) {
    result.outcome = PlanOutcome::invalid_goal;
    return result;
  }

  auto state_space = std::make_shared<ob::RealVectorStateSpace>(3);
  ob::RealVectorBounds bounds(3);
  for (int a = 0; a < 3; ++a) {
    double lo = std::min({box->min[a], start[a], goal[a]}), hi = std::max({box->max[a], start[a], goal[a]});
    if (a == 2) {
      lo = std::max(lo, std::min({options.altitude_min_m, start.z(), goal.z()}));
      hi = std::min(hi, std::max({options.altitude_max_m, start.z(), goal.z()}));
    }
    bounds.setLow(a, lo);
    bounds.setHigh(a, std::max(hi, lo + 1e-3));
  }
  state_space->setBounds(bounds);
  auto si = std::make_shared<ob::SpaceInformation>(state_space);
  si->setStateValidityChecker([&space](const ob::State* s) { return space.point_valid(to_eigen(s)); });
  si->setMotionValidator(std::make_shared<SubmapMotionValidator>(si, space));
  si->setup();

  auto problem = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<ob::RealVectorStateSpace> from(state_space), to(state_space);
  set_state(from, start);
  set_state(to, goal);
  problem->setStartAndGoalStates(from, to, options.goal_tolerance_m);
  auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  // OMPL's default threshold (0) is never met: the planner runs to its limit.
  if (options.near_straight_fraction > 0)
    objective->setCostThreshold(ob::Cost((1 + options.near_straight_fraction) * (goal - start).norm()));
  problem->setOptimizationObjective(objective);
  bool first = true;
  problem->setIntermediateSolutionCallback(
      [&](const ob::Planner*, const std::vector<const ob::State*>&, const ob::Cost&) {
        if (first) result.first_solution_ms = elapsed_ms(began);
        first = false;
      });

  ob::PlannerPtr planner = factories().at(options.planner)(si, options.range_m);
  planner->setProblemDefinition(problem);
  planner->setup();
  const double cap_ms = (options.iterations > 0 ? 10.0 : 1.0) * options.time_limit_s * 1e3;
  long checks = 0;
  const ob::PlannerTerminationCondition done([&] {
    if (options.iterations > 0 && ++checks > options.iterations) return true;
    return elapsed_ms(began) > cap_ms;
  });
  const ob::PlannerStatus status = planner->solve(done);
  if (status != ob::PlannerStatus::EXACT_SOLUTION || !problem->hasExactSolution()) {
    result.total_ms = elapsed_ms(began);
    return result;
  }
  auto& geometric = *problem->getSolutionPath()->as<og::PathGeometric>();
  if (first) result.first_solution_ms = elapsed_ms(began);  // planners without intermediate reports
  if (options.simplify) {
    og::PathSimplifier simplifier(si, problem->getGoal());
    simplifier.simplifyMax(geometric);
  }
  for (std::size_t i = 0; i < geometric.getStateCount(); ++i)
    result.path.push_back(to_eigen(geometric.getState(i)));
  result.path.front() = start;  // exactly, not within the goal tolerance
  result.path.back() = goal;
  // A final check at the fine resolution, of exactly the path handed out.
  for (std::size_t i = 1; i < result.path.size(); ++i) {
    if (!space.segment_valid(result.path[i - 1], result.path[i])) {
      result.path.clear();
      result.total_ms = elapsed_ms(began);
      return result;
    }
  }
  result.outcome = PlanOutcome::solved;
  result.length_m = path_length(result.path);
  result.total_ms = elapsed_ms(began);
  return result;
}

PathResult shortened_path(const SubmapSpace& space, const std::vector<Eigen::Vector3d>& chain) {
  const auto began = std::chrono::steady_clock::now();
  PathResult result;
  if (chain.size() < 2 || !space.point_valid(chain.front())) {
    result.total_ms = elapsed_ms(began);
    return result;
  }
  result.path.push_back(chain.front());
  for (std::size_t from = 0; from + 1 < chain.size();) {
    std::size_t to = from;
    while (to + 1 < chain.size() && space.segment_valid(chain[from], chain[to + 1])) ++to;
    if (to == from) {  // a link of the chain itself is not valid
      result.path.clear();
      result.total_ms = elapsed_ms(began);
      return result;
    }
    result.path.push_back(chain[to]);
    from = to;
  }
  result.outcome = PlanOutcome::solved;
  result.length_m = path_length(result.path);
  result.total_ms = result.first_solution_ms = elapsed_ms(began);
  return result;
}

}  // namespace canopy::planner
