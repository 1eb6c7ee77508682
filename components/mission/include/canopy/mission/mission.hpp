// Missions: goal sequences in the estimator's world frame W, and the bookkeeping of
// flying them — a goal is reached when the estimated position is within tolerance (a
// goal before the last within its pass radius), each goal has a timeout, a collision
// ends the mission as failed.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "canopy/fields.hpp"

namespace canopy::mission {

struct LawnmowerOptions {
  double origin_x_m = 0, origin_y_m = 0;  // where the first lane starts
  double length_m = 40;                   // along x (the lanes)
  double width_m = 20;                    // along y (across the lanes)
  double lane_spacing_m = 10;
  double altitude_m = 1.5;
  bool IsValid(std::string* error) const;
  template <class Visit>
  void visit_fields(Visit&& visit) {
    visit(field("origin.x", origin_x_m, "first lane's start x in W [m]"));
    visit(field("origin.y", origin_y_m, "first lane's start y in W [m]"));
    visit(field("length_m", length_m, "lane length along x [m]", Bounds::range(0.1, 1e5)));
    visit(field("width_m", width_m, "area width across the lanes (y) [m]", Bounds::range(0, 1e5)));
    visit(field("lane_spacing_m", lane_spacing_m, "distance between lanes [m]", Bounds::range(0.1, 1e5)));
    visit(field("altitude_m", altitude_m, "flight altitude in W [m]"));
  }
};

// Lanes along x, alternating direction, `lane_spacing_m` apart across y: the start
// and end of every lane.
std::vector<Eigen::Vector3d> lawnmower(const LawnmowerOptions& options);
// The paper's variant that revisits mapped areas to trigger loop closures: after each
// lane from the second on, back to the middle of the previous lane, then on.
std::vector<Eigen::Vector3d> lawnmower_modified(const LawnmowerOptions& options);

struct OutAndBackOptions {
  double origin_x_m = 0, origin_y_m = 0;
  double distance_m = 80;  // the paper's anchoring benchmark: 80 m out, back, out again
  double heading_rad = 0;  // direction of "out" in W
  double altitude_m = 1.5;
  int legs = 3;           // out, back, out
  double spacing_m = 20;  // intermediate goals at most this far apart
  bool IsValid(std::string* error) const;
  template <class Visit>
  void visit_fields(Visit&& visit) {
    visit(field("origin.x", origin_x_m, "start x in W [m]"));
    visit(field("origin.y", origin_y_m, "start y in W [m]"));
    visit(field("distance_m", distance_m, "how far out [m]", Bounds::range(0.1, 1e5)));
    visit(field("heading_rad", heading_rad, "direction of 'out' in W [rad]"));
    visit(field("altitude_m", altitude_m, "flight altitude in W [m]"));
    visit(field("legs", legs, "out, back, out, …", Bounds::range(1, 1000)));
    visit(field("spacing_m", spacing_m, "intermediate goals at most this far apart [m]",
                Bounds::range(0.1, 1e5)));
  }
};

std::vector<Eigen::Vector3d> out_and_back(const OutAndBackOptions& options);

// The heading goal `index` is sent with: the way on past it, towards the next goal (the
// planner looks round the corner before it); the last goal's is the way it is approached,
// from the previous goal (a single goal: from `position`). 0 where that way is vertical.
double goal_heading(const std::vector<Eigen::Vector3d>& goals, std::size_t index,
                    const Eigen::Vector3d& position);

// After a goal timed out: go on with the next goal (the mission then fails at the end),
// or fail now.
enum class OnTimeout { skip, fail };
constexpr std::array<EnumName<OnTimeout>, 2> enum_names(OnTimeout) {
  return {{{OnTimeout::skip, "skip"}, {OnTimeout::fail, "fail"}}};
}

struct MissionOptions {
  double tolerance_m = 1.0;  // a goal is reached within this distance
  // A goal before the last is passed within max(pass_radius_m, tolerance_m): the next
  // goal then comes before the trajectory to this one brakes to rest, and the vehicle
  // flies on through it (PX4's waypoint acceptance radius).
  double pass_radius_m = 0;
  double goal_timeout_s = 120.0;  // per goal
  OnTimeout on_timeout = OnTimeout::skip;
  bool IsValid(std::string* error) const;
  template <class Visit>
  void visit_fields(Visit&& visit) {
    visit(field("tolerance_m", tolerance_m, "a goal is reached within this distance [m]",
                Bounds::range(0.01, 100)));
    visit(field("pass_radius_m", pass_radius_m,
                "a goal before the last is passed within this distance, flown through without braking "
                "(if more than tolerance_m) [m]",
                Bounds::range(0, 100)));
    visit(field("goal_timeout_s", goal_timeout_s, "time allowed per goal [s]", Bounds::range(0.1, 1e6)));
    visit(field("on_timeout", on_timeout,
                "after a timeout: go on (skip; the mission fails at the end) or fail now"));
  }
};

enum class MissionState : std::uint8_t { running = 0, completed = 1, failed = 2 };

struct MissionProgress {
  MissionState state = MissionState::running;
  std::size_t goal = 0;     // index of the current goal
  std::size_t reached = 0;  // goals reached so far
  std::size_t total = 0;
  bool goal_changed = false;  // a new current goal since the last update (also the first)
  std::string message;        // why it ended, or what just happened
};

class MissionTracker {
 public:
  // Throws std::invalid_argument for no goals, non-finite goals or invalid options.
  MissionTracker(std::vector<Eigen::Vector3d> goals, const MissionOptions& options);

  MissionProgress update(double now_s, const Eigen::Vector3d& position, std::uint32_t collisions);

 private:
  MissionProgress progress(bool changed, std::string message) const;
  void next_goal(double now_s);

  std::vector<Eigen::Vector3d> goals_;
  MissionOptions options_;
  std::size_t index_ = 0, reached_ = 0, skipped_ = 0;
  double goal_since_s_ = 0;
  bool started_ = false;
  MissionState state_ = MissionState::running;
  std::string end_message_;
};

}  // namespace canopy::mission
