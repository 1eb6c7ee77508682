// Path → time-parametrised trajectory. Each corner of the polyline is rounded by a
// parabolic blend (a quadratic Bézier from d before the corner to d after it), d at
// most `corner_blend_m` and half of either side, halved until the blend is valid; a
// corner no valid blend rounds (an optimal path hugs the margin of the trunk it turns
// around, and a blend cuts towards it) is moved outwards along its bisector, by 0.05,
// 0.1, … 0.3 m, to where both its sides stay valid and the longest blend rounds it; one
// that still has none stays sharp and is taken at a junction speed. The curve is timed
// along its arc length: speed ≤ v_max, lateral acceleration v²κ ≤ a_max/√2 and the tangential
// acceleration within what the lateral part leaves of |a| ≤ a_max (a friction circle:
// all of a_max on straights), from the start speed to rest at the end, by a forward and
// a backward pass. States are sampled every `dt_s` (and exactly at sharp corners, so
// chords stay on the polyline) with t, p, v, a and yaw along the direction of travel,
// so the forward camera looks where the drone goes, turned towards a point to look
// at (the goal) by at most `look_towards_max_rad`, so that the camera sees round a
// corner before the vehicle takes it and the direction of travel stays in view —
// turning from the start yaw at most `yaw_rate_max` (a yaw step would spin the
// vehicle faster than its linearised controller assumes).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "canopy/fields.hpp"

namespace canopy::planner {

struct TrajectoryOptions {
  double v_max = 3.0;           // [m/s], the paper's peak speed
  double a_max = 3.0;           // [m/s²]
  double dt_s = 0.05;           // sample spacing in time
  double corner_blend_m = 1.5;  // longest blend on either side of a corner (0: every corner sharp)
  double yaw_rate_max = 1.5;    // [rad/s]
  // Below the forward camera's half field of view (40° for the simulator's rig), so the
  // direction of travel stays in view with a margin.
  double look_towards_max_rad = 0.5;
  // Sharp corners are taken at the speed of a circle tangent to both sides passing this
  // close to the corner (0: stop at every sharp corner).
  double corner_deviation_m = 0.05;
  bool IsValid(std::string* error) const;
  template <class Visit>
  void visit_fields(Visit&& visit) {
    visit(field("v_max", v_max, "speed limit [m/s]", Bounds::range(0.01, 30)));
    // 3 m/s² leaves the controller's 25° tilt (4.6 m/s²) room for drag and for tracking.
    visit(field("a_max", a_max, "acceleration limit [m/s^2]", Bounds::range(0.01, 30)));
    visit(field("dt_s", dt_s, "trajectory sample spacing [s]", Bounds::range(0.001, 1)));
    visit(field("corner_blend_m", corner_blend_m,
                "longest blend on either side of a path corner [m] (0: corners sharp)",
                Bounds::range(0, 10)));
    visit(field("yaw_rate_max", yaw_rate_max, "fastest yaw turn of the reference [rad/s]",
                Bounds::range(0.01, 20)));
    visit(field("look_towards_max_rad", look_towards_max_rad,
                "largest turn of the heading from the direction of travel towards the goal [rad] "
                "(0: heading along travel)",
                Bounds::range(0, std::numbers::pi / 2)));
    visit(field(
        "corner_deviation_m", corner_deviation_m,
        "corners no valid blend rounds are taken as by a circle passing this close [m] (0: stop at them)",
        Bounds::range(0, 1)));
  }
};

struct TrajectoryState {
  double t = 0;  // [s] since the trajectory's start
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
  double yaw = 0;  // [rad], about W's z axis
};

using CurveValid = std::function<bool(const Eigen::Vector3d&, const Eigen::Vector3d&)>;

// `path` from the start (≥ 2 distinct points, every segment valid); `start_speed` along
// the path's initial direction [m/s]; `start_yaw` the vehicle's yaw now. A blend is
// accepted only when `curve_valid(a, b)` holds for every piece of it, and the blended
// trajectory only when it holds for the chords between its states; otherwise every
// corner is taken sharp. Throws std::invalid_argument on a path with fewer than two
// distinct points.
std::vector<TrajectoryState> make_trajectory(
    const std::vector<Eigen::Vector3d>& path, double start_speed, double start_yaw,
    const TrajectoryOptions& options, const CurveValid& curve_valid,
    const std::optional<Eigen::Vector3d>& look_towards = std::nullopt);

// The yaw about W's z axis of `direction` (its horizontal part), or `otherwise` when it
// is (nearly) vertical.
double yaw_of(const Eigen::Vector3d& direction, double otherwise);

// How hard the trajectories of `options` accelerate and brake where the path is straight
// [m/s²]: a_max, less 2 % for the discretisation of the curve.
double straight_line_deceleration(const TrajectoryOptions& options);

// A trajectory that stays at `position` and turns from `from_yaw` to `to_yaw` at
// `yaw_rate` [rad/s], then holds (to look somewhere before going there).
std::vector<TrajectoryState> turn_in_place(const Eigen::Vector3d& position, double from_yaw, double to_yaw,
                                           double yaw_rate, double dt_s);

}  // namespace canopy::planner
