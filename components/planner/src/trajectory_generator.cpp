#include "canopy/planner/trajectory_generator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace canopy::planner {

namespace {

std::vector<Eigen::Vector3d> drop_duplicates(const std::vector<Eigen::Vector3d>& points) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& p : points)
    if (out.empty() || (p - out.back()).norm() > 1e-6) out.push_back(p);
  return out;
}

// Points along a path, some of them corners of the polyline that are taken sharp.
struct CornerPath {
  std::vector<Eigen::Vector3d> points;
  std::vector<bool> sharp;
  void add(const Eigen::Vector3d& p) {
    if (!points.empty() && (p - points.back()).norm() <= 1e-9) return;
    points.push_back(p);
    sharp.push_back(false);
  }
  // Straight on to `to` in pieces of at most `spacing` (room for the timing to accelerate).
  void add_straight(const Eigen::Vector3d& to, double spacing) {
    const Eigen::Vector3d from = points.back();
    const int pieces = std::max(1, static_cast<int>(std::ceil((to - from).norm() / spacing)));
    for (int k = 1; k <= pieces; ++k) add(from + (to - from) * (double(k) / pieces));
  }
};

constexpr double kStraightSpacingM = 0.1;
constexpr double kShortestBlendM = 0.05;
constexpr int kBlendPieces = 16;

// The quadratic Bézier from `a` to `b` with control point `corner`, in kBlendPieces pieces.
std::vector<Eigen::Vector3d> parabolic_blend(const Eigen::Vector3d& a, const Eigen::Vector3d& corner,
                                             const Eigen::Vector3d& b) {
  std::vector<Eigen::Vector3d> points;
  for (int k = 0; k <= kBlendPieces; ++k) {
    const double u = static_cast<double>(k) / kBlendPieces;
    points.push_back((1 - u) * (1 - u) * a + 2 * u * (1 - u) * corner + u * u * b);
  }
  return points;
}

// The blend that rounds `corner` between `from` and `to`: from d before the corner to d
// after it, d at most blend_max and half of either side (blends never overlap), halved
// until every piece of it is valid; empty when none of at least kShortestBlendM is.
std::vector<Eigen::Vector3d> rounding(const Eigen::Vector3d& from, const Eigen::Vector3d& corner,
                                      const Eigen::Vector3d& to, double blend_max, const CurveValid& valid) {
  const Eigen::Vector3d in = corner - from, out = to - corner;
  for (double d = std::min({blend_max, 0.5 * in.norm(), 0.5 * out.norm()}); d >= kShortestBlendM; d *= 0.5) {
    std::vector<Eigen::Vector3d> blend =
        parabolic_blend(corner - d * in.normalized(), corner, corner + d * out.normalized());
    bool blend_valid = true;
    for (std::size_t k = 1; blend_valid && k < blend.size(); ++k) blend_valid = valid(blend[k - 1], blend[k]);
    if (blend_valid) return blend;
  }
  return {};
}

// The polyline with the corners no blend rounds (an optimal path hugs the margin of the
// trunk it turns around, and a blend cuts the corner towards it) moved outwards along
// their bisector, by kReliefStepM, 2·kReliefStepM, … up to kLongestReliefM, to where
// both sides stay valid and the longest blend rounds it (the least move of equals): the
// blend then cuts back towards where the corner was, and the corner is flown at speed
// instead of almost stopping.
std::vector<Eigen::Vector3d> relieved(std::vector<Eigen::Vector3d> polyline, double blend_max,
                                      const CurveValid& valid) {
  constexpr double kReliefStepM = 0.05, kLongestReliefM = 0.3;
  for (std::size_t i = 1; i + 1 < polyline.size(); ++i) {
    const Eigen::Vector3d &from = polyline[i - 1], &to = polyline[i + 1];
    const Eigen::Vector3d corner = polyline[i];
    const Eigen::Vector3d outwards = (corner - from).normalized() - (to - corner).normalized();
    if (outwards.norm() < 1e-6 || !rounding(from, corner, to, blend_max, valid).empty()) continue;
    double longest_blend = 0;
    for (double relief = kReliefStepM; relief <= kLongestReliefM + 1e-9; relief += kReliefStepM) {
      const Eigen::Vector3d moved = corner + relief * outwards.normalized();
      if (!valid(from, moved) || !valid(moved, to)) continue;
      const std::vector<Eigen::Vector3d> blend = rounding(from, moved, to, blend_max, valid);
      if (!blend.empty() && (blend.front() - moved).norm() > longest_blend + 1e-9) {
        longest_blend = (blend.front() - moved).norm();
        polyline[i] = moved;
      }
    }
  }
  return polyline;
}

// The polyline with each corner rounded by its blend (see rounding); a corner none rounds
// validly stays sharp.
CornerPath blended(const std::vector<Eigen::Vector3d>& polyline, double blend_max, const CurveValid& valid) {
  CornerPath path;
  path.add(polyline.front());
  for (std::size_t i = 1; i + 1 < polyline.size(); ++i) {
    const std::vector<Eigen::Vector3d> blend =
        rounding(polyline[i - 1], polyline[i], polyline[i + 1], blend_max, valid);
    if (blend.empty()) {
      path.add_straight(polyline[i], kStraightSpacingM);
      path.sharp.back() = true;
      continue;
    }
    path.add_straight(blend.front(), kStraightSpacingM);
    for (const Eigen::Vector3d& p : blend) path.add(p);
  }
  path.add_straight(polyline.back(), kStraightSpacingM);
  return path;
}

// The polyline with every corner sharp.
CornerPath sharp_corners(const std::vector<Eigen::Vector3d>& polyline) {
  CornerPath path;
  path.add(polyline.front());
  for (std::size_t i = 1; i < polyline.size(); ++i) {
    path.add_straight(polyline[i], kStraightSpacingM);
    if (i + 1 < polyline.size()) path.sharp.back() = true;
  }
  return path;
}

// A dense curve timed along its arc length.
struct TimedCurve {
  std::vector<Eigen::Vector3d> points;
  std::vector<double> s, v, t;             // arc length, speed, time at the points
  std::vector<Eigen::Vector3d> tangent;    // unit direction of travel at the points
  std::vector<Eigen::Vector3d> curvature;  // curvature vector dT/ds at the points
  std::vector<std::size_t> corners;        // of a polyline: sampled exactly, so chords stay on it
};

TimedCurve time_curve(CornerPath path, double start_speed, const TrajectoryOptions& o) {
  TimedCurve c;
  c.points = std::move(path.points);
  const std::size_t n = c.points.size();
  c.s.assign(n, 0);
  for (std::size_t i = 1; i < n; ++i) c.s[i] = c.s[i - 1] + (c.points[i] - c.points[i - 1]).norm();
  c.curvature.assign(n, Eigen::Vector3d::Zero());
  c.tangent.assign(n, Eigen::Vector3d::Zero());
  c.tangent.front() = (c.points[1] - c.points[0]).normalized();
  c.tangent.back() = (c.points[n - 1] - c.points[n - 2]).normalized();
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const Eigen::Vector3d in = (c.points[i] - c.points[i - 1]).normalized();
    const Eigen::Vector3d out = (c.points[i + 1] - c.points[i]).normalized();
    c.curvature[i] = (out - in) / (0.5 * (c.s[i + 1] - c.s[i - 1]));
    const Eigen::Vector3d mean = in + out;
    c.tangent[i] = mean.norm() > 1e-9 ? mean.normalized() : out;  // a full reversal: leave along `out`
  }
  // |a| ≤ a_max, less 2 % for the discretisation of the curve, shared as a friction
  // circle: curvature bounds the speed so that the lateral part v²κ stays within
  // a_max/√2, and the tangential part gets what the lateral part leaves (all of it on
  // straights, where the vehicle accelerates and brakes hardest).
  const double a_total = straight_line_deceleration(o);
  const double a_lateral = a_total / std::numbers::sqrt2;
  c.v.assign(n, o.v_max);
  for (std::size_t i = 0; i < n; ++i) {
    const double kappa = c.curvature[i].norm();
    if (kappa > 1e-9) c.v[i] = std::min(c.v[i], std::sqrt(a_lateral / kappa));
    // A sharp corner (its curvature is a spike): taken at the speed of a circle tangent
    // to both sides that passes within corner_deviation_m of the corner (a junction
    // speed, as CNC planners do); the turn itself is left to the controller, so the
    // curvature spike is no feed-forward.
    if (path.sharp[i] && kappa > 1e-6) {
      const Eigen::Vector3d in = (c.points[i] - c.points[i - 1]).normalized();
      const Eigen::Vector3d out = (c.points[i + 1] - c.points[i]).normalized();
      const double turn = std::acos(std::clamp(in.dot(out), -1.0, 1.0));
      const double half_opening = std::cos(0.5 * turn);  // sine of half the angle between the sides
      c.v[i] = half_opening < 1 - 1e-12
                   ? std::min(o.v_max,
                              std::sqrt(a_lateral * o.corner_deviation_m * half_opening / (1 - half_opening)))
                   : o.v_max;
      c.curvature[i].setZero();
      c.corners.push_back(i);
    }
  }
  // The tangential budget of a piece: what the larger lateral acceleration of its ends
  // leaves, at the speeds the pass gives them (the end's found by a fixed point from its
  // speed bound; the passes only lower speeds, so this bounds the final lateral part).
  auto tangential = [&](std::size_t from, std::size_t to, double speed_to) {
    const double lateral = std::max(c.v[from] * c.v[from] * c.curvature[from].norm(),
                                    speed_to * speed_to * c.curvature[to].norm());
    return std::sqrt(std::max(0.0, a_total * a_total - lateral * lateral));
  };
  // The fastest speed at point `to` from the neighbouring point `from` at its speed so
  // far, within to's bound.
  auto reached = [&](std::size_t from, std::size_t to) {
    const double ds = std::abs(c.s[to] - c.s[from]);
    double v_to = c.v[to];
    for (int iteration = 0; iteration < 2; ++iteration)
      v_to = std::min(c.v[to], std::sqrt(c.v[from] * c.v[from] + 2 * tangential(from, to, v_to) * ds));
    return v_to;
  };
  c.v.front() = std::min(std::max(start_speed, 0.0), c.v.front());
  c.v.back() = 0;
  for (std::size_t i = 1; i < n; ++i) c.v[i] = reached(i - 1, i);
  for (std::size_t i = n - 1; i-- > 0;) c.v[i] = std::min(c.v[i], reached(i + 1, i));
  c.t.assign(n, 0);
  for (std::size_t i = 1; i < n; ++i) {
    const double mean = 0.5 * (c.v[i] + c.v[i - 1]);
    c.t[i] = c.t[i - 1] + (c.s[i] - c.s[i - 1]) / std::max(mean, 1e-6);
  }
  return c;
}

// The heading wanted at `position` moving along `tangent`: along travel, turned towards
// `look_towards` by at most `max_turn`. The turn fades out for a point behind (where its
// side would flip with every small move) and is zero straight behind.
double wanted_yaw(const Eigen::Vector3d& position, const Eigen::Vector3d& tangent, double yaw,
                  const std::optional<Eigen::Vector3d>& look_towards, double max_turn) {
  const double travel = yaw_of(tangent, yaw);
  if (!look_towards) return travel;
  const double off = std::remainder(yaw_of(*look_towards - position, travel) - travel, 2 * std::numbers::pi);
  const double behind = std::clamp(2 - 2 * std::abs(off) / std::numbers::pi, 0.0, 1.0);
  return travel + behind * std::clamp(off, -max_turn, max_turn);
}

std::vector<TrajectoryState> sample(const TimedCurve& c, double start_yaw, const TrajectoryOptions& options,
                                    const std::optional<Eigen::Vector3d>& look_towards) {
  const double dt = options.dt_s;
  std::vector<TrajectoryState> states;
  const std::size_t n = c.points.size();
  const double duration = c.t.back();
  // Every dt, and exactly at the corners of a polyline: the chords between states then
  // lie on the path, whose clearance was checked.
  std::vector<double> times;
  const int count = static_cast<int>(std::ceil(duration / dt));
  for (int k = 0; k <= count; ++k) times.push_back(std::min(k * dt, duration));
  for (const std::size_t j : c.corners) times.push_back(c.t[j]);
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end(), [](double a, double b) { return b - a < 1e-6; }),
              times.end());
  double yaw = start_yaw;
  std::size_t i = 0;  // segment [i, i + 1] holds the sample time
  for (const double time : times) {
    while (i + 2 < n && c.t[i + 1] <= time) ++i;
    const double ds = c.s[i + 1] - c.s[i], dt_seg = c.t[i + 1] - c.t[i];
    const double accel = dt_seg > 0 ? (c.v[i + 1] - c.v[i]) / dt_seg : 0.0;  // constant along the segment
    const double tau = time - c.t[i];
    const double travelled = std::clamp(c.v[i] * tau + 0.5 * accel * tau * tau, 0.0, ds);
    const double f = ds > 0 ? travelled / ds : 0.0;
    const double speed = std::max(0.0, c.v[i] + accel * tau);
    // Direction interpolated between the points, so that velocity is continuous; next
    // to a stop (a corner of the polyline) the segment's own direction.
    const Eigen::Vector3d blend = (1 - f) * c.tangent[i] + f * c.tangent[i + 1];
    const bool stop = std::min(c.v[i], c.v[i + 1]) < 1e-6;  // a reversal's junction speed is ~1e-8
    const Eigen::Vector3d tangent = !stop && blend.norm() > 1e-9
                                        ? blend.normalized()
                                        : Eigen::Vector3d((c.points[i + 1] - c.points[i]) / ds);
    Eigen::Vector3d kappa = (1 - f) * c.curvature[i] + f * c.curvature[i + 1];
    kappa -= kappa.dot(tangent) * tangent;  // normal to the direction of travel
    TrajectoryState state;
    state.t = time;
    state.position = c.points[i] + f * (c.points[i + 1] - c.points[i]);
    state.velocity = speed * tangent;
    state.acceleration = accel * tangent + speed * speed * kappa;
    const double wanted =
        wanted_yaw(state.position, tangent, yaw, look_towards, options.look_towards_max_rad);
    const double step = options.yaw_rate_max * (states.empty() ? 0.0 : time - states.back().t);
    yaw = std::remainder(yaw + std::clamp(std::remainder(wanted - yaw, 2 * std::numbers::pi), -step, step),
                         2 * std::numbers::pi);
    state.yaw = yaw;
    states.push_back(state);
  }
  states.back().velocity.setZero();
  states.back().acceleration.setZero();
  return states;
}

}  // namespace

double yaw_of(const Eigen::Vector3d& direction, double otherwise) {
  return direction.head<2>().norm() > 1e-3 ? std::atan2(direction.y(), direction.x()) : otherwise;
}

double straight_line_deceleration(const TrajectoryOptions& options) { return 0.98 * options.a_max; }

bool TrajectoryOptions::IsValid(std::string* error) const {
  if (!(v_max > 0)) return invalid(error, "TrajectoryOptions: v_max must be > 0, got ", v_max);
  if (!(a_max > 0)) return invalid(error, "TrajectoryOptions: a_max must be > 0, got ", a_max);
  if (!(dt_s > 0)) return invalid(error, "TrajectoryOptions: dt_s must be > 0, got ", dt_s);
  if (!(corner_blend_m >= 0))
    return invalid(error, "TrajectoryOptions: corner_blend_m must be >= 0, got ", corner_blend_m);
  if (!(corner_deviation_m >= 0))
    return invalid(error, "TrajectoryOptions: corner_deviation_m must be >= 0, got ", corner_deviation_m);
  if (!(yaw_rate_max > 0))
    return invalid(error, "TrajectoryOptions: yaw_rate_max must be > 0, got ", yaw_rate_max);
  if (!(look_towards_max_rad >= 0 && look_towards_max_rad <= std::numbers::pi / 2))
    return invalid(error, "TrajectoryOptions: look_towards_max_rad must be in [0, pi/2], got ",
                   look_towards_max_rad);
  return true;
}

std::vector<TrajectoryState> make_trajectory(const std::vector<Eigen::Vector3d>& path, double start_speed,
                                             double start_yaw, const TrajectoryOptions& options,
                                             const CurveValid& curve_valid,
                                             const std::optional<Eigen::Vector3d>& look_towards) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  const std::vector<Eigen::Vector3d> polyline = drop_duplicates(path);
  if (polyline.size() < 2) throw std::invalid_argument("make_trajectory: the path needs two distinct points");
  if (options.corner_blend_m > 0) {
    const std::vector<Eigen::Vector3d> rounded = relieved(polyline, options.corner_blend_m, curve_valid);
    auto states =
        sample(time_curve(blended(rounded, options.corner_blend_m, curve_valid), start_speed, options),
               start_yaw, options, look_towards);
    // What the controller follows is the states, linearly interpolated: check those chords too.
    bool chords_valid = true;
    for (std::size_t i = 1; chords_valid && i < states.size(); ++i)
      chords_valid = curve_valid(states[i - 1].position, states[i].position);
    if (chords_valid) return states;
  }
  return sample(time_curve(sharp_corners(polyline), start_speed, options), start_yaw, options, look_towards);
}

std::vector<TrajectoryState> turn_in_place(const Eigen::Vector3d& position, double from_yaw, double to_yaw,
                                           double yaw_rate, double dt_s) {
  const double turn = std::remainder(to_yaw - from_yaw, 2 * std::numbers::pi);
  const int steps = std::max(1, static_cast<int>(std::ceil(std::abs(turn) / (yaw_rate * dt_s))));
  std::vector<TrajectoryState> states;
  for (int k = 0; k <= steps; ++k) {
    TrajectoryState s;
    s.t = k * dt_s;
    s.position = position;
    s.yaw = from_yaw + turn * k / steps;
    states.push_back(s);
  }
  return states;
}

}  // namespace canopy::planner
