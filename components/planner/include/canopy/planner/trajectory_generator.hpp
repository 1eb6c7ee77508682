// Path → time-parametrised trajectory. The polyline is smoothed by a uniform cubic
// B-spline over control points spaced `smoothing_spacing_m` along it (straight parts
// stay exactly straight, corners are rounded within about a third of the spacing), then
// timed along its arc length: speed ≤ v_max, lateral acceleration v²κ and tangential
// acceleration each ≤ a_max/√2 (so |a| ≤ a_max), from the start speed to rest at the
// end, by a forward and a backward pass. States are sampled every `dt_s` (and exactly
// at the corners of an unsmoothed polyline, so chords stay on it) with t, p, v,
// a and yaw along the direction of travel, so the forward camera looks where the
// drone goes — turning from the start yaw at most `yaw_rate_max` (a yaw step would
// spin the vehicle faster than its linearised controller assumes).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

namespace canopy::planner {

struct TrajectoryOptions {
  double v_max = 3.0;                // [m/s], the paper's peak speed
  double a_max = 2.0;                // [m/s²]
  double dt_s = 0.05;                // sample spacing in time
  double smoothing_spacing_m = 0.5;  // 0: no smoothing (the polyline, stopping at corners)
  double yaw_rate_max = 1.5;         // [rad/s]
  // The unsmoothed polyline's corners are taken at the speed of a circle tangent to
  // both sides passing this close to the corner (0: stop at every corner).
  double corner_deviation_m = 0.05;
  bool IsValid(std::string* error) const;
};

struct TrajectoryState {
  double t = 0;  // [s] since the trajectory's start
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
  double yaw = 0;  // [rad], about W's z axis
};

// `path` from the start (≥ 2 distinct points); `start_speed` along the path's initial
// direction [m/s]; `start_yaw` the vehicle's yaw now. The curve is accepted only
// when `curve_valid(a, b)` holds for every piece of it; otherwise the unsmoothed
// polyline (valid by construction) is timed instead. Throws std::invalid_argument on
// a path with fewer than two distinct points.
std::vector<TrajectoryState> make_trajectory(
    const std::vector<Eigen::Vector3d>& path, double start_speed, double start_yaw,
    const TrajectoryOptions& options,
    const std::function<bool(const Eigen::Vector3d&, const Eigen::Vector3d&)>& curve_valid);

// A trajectory that stays at `position` and turns from `from_yaw` to `to_yaw` at
// `yaw_rate` [rad/s], then holds (to look somewhere before going there).
std::vector<TrajectoryState> turn_in_place(const Eigen::Vector3d& position, double from_yaw, double to_yaw,
                                           double yaw_rate, double dt_s);

}  // namespace canopy::planner
