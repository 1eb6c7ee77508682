#include "canopy/mpc/linear_mpc.hpp"

#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "canopy/mpc/box_qp.hpp"

namespace canopy::mpc {

bool LinearMpcOptions::IsValid(std::string* error) const {
  const auto fail = [error](const char* what, auto... values) {
    return invalid(error, "LinearMpcOptions: ", what, ", got ", values...);
  };
  if (horizon < 1) return fail("horizon must be >= 1", horizon);
  if (!(step_s > 0)) return fail("step_s must be > 0", step_s);
  if (!(mass_kg > 0)) return fail("mass_kg must be > 0", mass_kg);
  if (!(gravity_mps2 > 0)) return fail("gravity_mps2 must be > 0", gravity_mps2);
  if (!(drag_per_s >= 0)) return fail("drag_per_s must be >= 0", drag_per_s);
  if (!(attitude_time_constant_s > 0))
    return fail("attitude_time_constant_s must be > 0", attitude_time_constant_s);
  if (!(attitude_gain > 0)) return fail("attitude_gain must be > 0", attitude_gain);
  if (!(max_tilt_deg > 0 && max_tilt_deg < 80)) return fail("max_tilt_deg must be in (0, 80)", max_tilt_deg);
  const double hover_n = mass_kg * gravity_mps2;
  if (!(min_thrust_n >= 0 && max_thrust_n > hover_n && min_thrust_n < hover_n))
    return fail("min_thrust_n and max_thrust_n must bracket the hover thrust m·g", min_thrust_n, " and ",
                max_thrust_n, " N for m·g = ", hover_n, " N");
  for (const auto& [name, weight] : {std::pair{"weight.position", weight_position},
                                     {"weight.velocity", weight_velocity},
                                     {"weight.attitude", weight_attitude},
                                     {"weight.height", weight_height},
                                     {"weight.climb", weight_climb}})
    if (!(weight >= 0)) return invalid(error, "LinearMpcOptions: ", name, " must be >= 0, got ", weight);
  if (!(weight_tilt_input > 0))
    return fail("weight.tilt_input must be > 0 (the QP must be convex)", weight_tilt_input);
  if (!(weight_thrust > 0)) return fail("weight.thrust must be > 0 (the QP must be convex)", weight_thrust);
  if (!(max_speed_mps >= 0)) return fail("max_speed_mps must be >= 0 (0: no limit)", max_speed_mps);
  if (!(max_accel_mps2 > 0)) return fail("max_accel_mps2 must be > 0", max_accel_mps2);
  return true;
}

namespace {

// The reference `steps` sample steps from sample 0 (fractional; before sample 0 it is
// extrapolated back along sample 0's velocity, after the last one it holds the last).
ReferencePoint sample_at(const std::vector<ReferencePoint>& reference, double steps, double step_s) {
  if (steps <= 0) {
    ReferencePoint r = reference.front();
    r.position += r.velocity * (steps * step_s);
    return r;
  }
  const auto last = static_cast<double>(reference.size() - 1);
  if (steps >= last) return reference.back();
  const auto i = static_cast<std::size_t>(steps);
  const double f = steps - static_cast<double>(i);
  const ReferencePoint &a = reference[i], &b = reference[i + 1];
  ReferencePoint r;
  r.position = a.position + f * (b.position - a.position);
  r.velocity = a.velocity + f * (b.velocity - a.velocity);
  r.acceleration = a.acceleration + f * (b.acceleration - a.acceleration);
  r.yaw = a.yaw + f * std::remainder(b.yaw - a.yaw, 2 * M_PI);
  return r;
}

// Below this share of g the thrust direction is too uncertain to carry a tilt.
constexpr double kMinVerticalShare = 0.1;

// The attitude and thrust whose specific force is (a_x, a_y, f_z) in the yaw-aligned
// frame: the body z axis Rz(ψ)·Ry(θ)·Rx(φ)·e_z = (cos φ sin θ, −sin φ, cos φ cos θ)
// along it, each tilt within its limit, and the thrust that keeps f_z.
AttitudeCommand command_for(double accel_x, double accel_y, double f_z, double yaw,
                            const LinearMpcOptions& o) {
  const double max_tilt = o.max_tilt_deg * M_PI / 180.0;
  AttitudeCommand command;
  command.yaw = yaw;
  command.pitch = std::clamp(std::atan2(accel_x, f_z), -max_tilt, max_tilt);
  command.roll = std::clamp(std::atan2(-accel_y, std::hypot(accel_x, f_z)), -max_tilt, max_tilt);
  const double tilt_cosine = std::cos(command.roll) * std::cos(command.pitch);
  command.thrust_n = std::clamp(o.mass_kg * f_z / tilt_cosine, o.min_thrust_n, o.max_thrust_n);
  return command;
}

}  // namespace

std::vector<ReferencePoint> speed_governed(const std::vector<ReferencePoint>& reference,
                                           const Eigen::Vector3d& position, const Eigen::Vector3d& velocity,
                                           const SpeedLimit& limit, double step_s) {
  // Below this reference speed there is no path direction to be behind on.
  constexpr double kMovingMps = 0.1;
  // A vehicle behind its reference along the reference's direction of travel is given
  // the reference delayed by that lag (at most the horizon): catching up would need more
  // than the reference's own speed, which may be the limit already.
  // Below the limit the delay is taken back, as a first-order decay whose speed-up stays
  // within a share of what the limit leaves above the horizon's fastest sample (a delay
  // held at any speed kept the lag of every acceleration for the rest of the flight,
  // behind a reference that the planner continues from; a share of what it leaves above
  // the present speed alone overshot the limit as the reference accelerated).
  constexpr double kCatchUpShare = 0.25, kShortestCatchUpS = 1.0;
  const ReferencePoint& now = reference.front();
  const double speed = now.velocity.norm();
  double delay_s = 0, catch_up_s = std::numeric_limits<double>::infinity();
  if (speed > kMovingMps) {
    const double lag_m = (now.position - position).dot(now.velocity / speed);
    delay_s = std::clamp(lag_m / speed, 0.0, static_cast<double>(reference.size() - 1) * step_s);
    double fastest_mps = 0;
    for (const ReferencePoint& r : reference) fastest_mps = std::max(fastest_mps, r.velocity.norm());
    const double headroom_mps = limit.speed_mps - fastest_mps;
    if (delay_s > 0 && headroom_mps > 0)
      catch_up_s = std::max(kShortestCatchUpS, lag_m / (kCatchUpShare * headroom_mps));
  }
  // What remains (an offset across the path, a lag beyond the horizon, a reference that
  // jumped) is closed by a pursuit that a vehicle at the limit can fly: from the vehicle's
  // position and velocity, each step heads for its reference sample at the limit, its
  // velocity turned by at most max_accel·Ts; samples within one step of the previous are
  // kept. (Pursuing at the limit without turning the velocity gradually asked for a
  // sideways or reversed velocity at once, and the vehicle's sum of old and new velocity
  // overshot the limit.)
  auto capped = [](const Eigen::Vector3d& v, double norm) {
    return v.norm() > norm ? Eigen::Vector3d(v * (norm / v.norm())) : v;
  };
  std::vector<ReferencePoint> governed;
  governed.reserve(reference.size());
  Eigen::Vector3d previous = position, previous_velocity = capped(velocity, limit.speed_mps);
  for (std::size_t k = 0; k < reference.size(); ++k) {
    const double delay_k_s = delay_s * std::exp(-static_cast<double>(k) * step_s / catch_up_s);
    ReferencePoint r = sample_at(reference, static_cast<double>(k) - delay_k_s / step_s, step_s);
    r.velocity = capped(r.velocity * (1 + delay_k_s / catch_up_s), limit.speed_mps);  // × dτ/dt
    const Eigen::Vector3d step = r.position - previous;
    if (k == 0) {
      r.position = position;
    } else if (step.norm() > limit.speed_mps * step_s) {
      const Eigen::Vector3d heading = step * (limit.speed_mps / step.norm());
      const Eigen::Vector3d v =
          capped(previous_velocity + capped(heading - previous_velocity, limit.accel_mps2 * step_s),
                 limit.speed_mps);
      r.acceleration = (v - previous_velocity) / step_s;
      r.velocity = v;
      r.position = previous + v * step_s;
    }
    previous = r.position;
    previous_velocity = k == 0 ? previous_velocity : r.velocity;
    governed.push_back(r);
  }
  return governed;
}

DiscreteModel discretize_zoh(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double step_s) {
  const Eigen::Index n = A.rows(), m = B.cols();
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + m, n + m);
  M.topLeftCorner(n, n) = A;
  M.topRightCorner(n, m) = B;
  const Eigen::MatrixXd E = (M * step_s).exp();
  return {E.topLeftCorner(n, n), E.topRightCorner(n, m)};
}

EulerZYX euler_zyx(const Eigen::Matrix3d& R) {
  EulerZYX e;
  e.yaw = std::atan2(R(1, 0), R(0, 0));
  const Eigen::Matrix3d R_tilt =
      Eigen::AngleAxisd(e.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix().transpose() * R;
  e.pitch = std::asin(std::clamp(-R_tilt(2, 0), -1.0, 1.0));  // R_tilt = Ry(pitch)·Rx(roll)
  e.roll = std::atan2(R_tilt(2, 1), R_tilt(2, 2));
  return e;
}

Eigen::Quaterniond AttitudeCommand::attitude() const {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
}

LinearMpc::Axis LinearMpc::make_axis(const Eigen::MatrixXd& A_c, const Eigen::MatrixXd& B_c,
                                     const Eigen::VectorXd& weights, double input_weight, double lo,
                                     double hi) const {
  const Eigen::Index n = A_c.rows();
  const int N = options_.horizon;
  Axis axis;
  const DiscreteModel model = discretize_zoh(A_c, B_c, options_.step_s);
  axis.A = model.A;
  axis.B = model.B;
  axis.Phi = Eigen::MatrixXd::Zero(n * N, n);
  axis.Gamma = Eigen::MatrixXd::Zero(n * N, N);
  Eigen::MatrixXd power = Eigen::MatrixXd::Identity(n, n);
  for (int k = 0; k < N; ++k) {
    power = axis.A * power;
    axis.Phi.block(n * k, 0, n, n) = power;
    for (int j = 0; j <= k; ++j) {
      Eigen::MatrixXd response = axis.B;
      for (int i = 0; i < k - j; ++i) response = axis.A * response;
      axis.Gamma.block(n * k, j, n, 1) = response;
    }
  }
  Eigen::VectorXd q(n * N);
  for (int k = 0; k < N; ++k) q.segment(n * k, n) = weights;
  axis.GammaTQ = axis.Gamma.transpose() * q.asDiagonal();
  axis.H = axis.GammaTQ * axis.Gamma + input_weight * Eigen::MatrixXd::Identity(N, N);
  axis.input_weight = input_weight;
  axis.lo = Eigen::VectorXd::Constant(N, lo);
  axis.hi = Eigen::VectorXd::Constant(N, hi);
  axis.warm = Eigen::VectorXd::Zero(N).cwiseMax(axis.lo).cwiseMin(axis.hi);
  return axis;
}

LinearMpc::LinearMpc(const LinearMpcOptions& options)
    : options_(options), vertical_specific_force_(options.gravity_mps2) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  const double g = options.gravity_mps2, d = options.drag_per_s, tau = options.attitude_time_constant_s;
  // The lateral input is the horizontal acceleration over g; at hover it is tan(tilt).
  const double tilt = std::tan(options.max_tilt_deg * M_PI / 180.0);
  Eigen::MatrixXd A(3, 3), B(3, 1);
  A << 0, 1, 0, 0, -d, g, 0, 0, -1 / tau;
  B << 0, 0, options.attitude_gain / tau;
  Eigen::VectorXd lateral(3);
  lateral << options.weight_position, options.weight_velocity, options.weight_attitude;
  x_ = make_axis(A, B, lateral, options.weight_tilt_input, -tilt, tilt);
  y_ = make_axis(A, B, lateral, options.weight_tilt_input, -tilt, tilt);
  Eigen::MatrixXd Az(2, 2), Bz(2, 1);
  Az << 0, 1, 0, -d;
  Bz << 0, 1 / options.mass_kg;
  Eigen::VectorXd vertical(2);
  vertical << options.weight_height, options.weight_climb;
  const double hover = options.mass_kg * g;
  z_ = make_axis(Az, Bz, vertical, options.weight_thrust, options.min_thrust_n - hover,
                 options.max_thrust_n - hover);
}

void LinearMpc::reset() {
  vertical_specific_force_ = options_.gravity_mps2;
  for (Axis* axis : {&x_, &y_, &z_})
    axis->warm = Eigen::VectorXd::Zero(axis->warm.size()).cwiseMax(axis->lo).cwiseMin(axis->hi);
}

double LinearMpc::solve_axis(Axis& axis, const Eigen::VectorXd& x0, const Eigen::VectorXd& reference,
                             const Eigen::VectorXd& input_reference, MpcReport* report) {
  // f = Γᵀ Q (Φ x0 − r) − R u_r: the cost's linear term; H was built once.
  const Eigen::VectorXd f = axis.GammaTQ * (axis.Phi * x0 - reference) - axis.input_weight * input_reference;
  const BoxQpResult result = solve_box_qp(axis.H, f, axis.lo, axis.hi, axis.warm);
  // Warm start for the next step: this solution shifted by one step.
  const Eigen::Index N = result.u.size();
  axis.warm.head(N - 1) = result.u.tail(N - 1);
  axis.warm[N - 1] = result.u[N - 1];
  if (report != nullptr) {
    report->converged = report->converged && result.converged;
    report->iterations += result.iterations;
  }
  return result.u[0];
}

AttitudeCommand LinearMpc::solve(const VehicleState& state, const std::vector<ReferencePoint>& requested,
                                 MpcReport* report) {
  const int N = options_.horizon;
  if (static_cast<int>(requested.size()) < N + 1) {
    throw std::invalid_argument("LinearMpc::solve needs horizon + 1 = " + std::to_string(N + 1) +
                                " reference samples, got " + std::to_string(requested.size()));
  }
  const std::vector<ReferencePoint> reference =
      options_.max_speed_mps > 0
          ? speed_governed(requested, state.position, state.velocity,
                           {options_.max_speed_mps, options_.max_accel_mps2}, options_.step_s)
          : requested;
  if (report != nullptr) *report = MpcReport{};
  const double g = options_.gravity_mps2;
  // Current yaw and tilt, and everything in the yaw-aligned frame.
  const Eigen::Matrix3d R = state.attitude.normalized().toRotationMatrix();
  const auto [roll, pitch, yaw] = euler_zyx(R);
  const Eigen::Matrix3d R_yaw = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d p = R_yaw.transpose() * state.position, v = R_yaw.transpose() * state.velocity;
  Eigen::VectorXd rx(3 * N), ry(3 * N), rz(2 * N), ux(N), uy(N), uz(N);
  for (int k = 0; k < N; ++k) {  // inputs u_0 … u_{N-1}
    const ReferencePoint& r = reference[static_cast<std::size_t>(k)];
    const Eigen::Vector3d rv = R_yaw.transpose() * r.velocity, ra = R_yaw.transpose() * r.acceleration;
    ux[k] = (ra.x() + options_.drag_per_s * rv.x()) / g / options_.attitude_gain;
    uy[k] = (ra.y() + options_.drag_per_s * rv.y()) / g / options_.attitude_gain;
    uz[k] = options_.mass_kg * (ra.z() + options_.drag_per_s * rv.z());
  }
  for (int k = 1; k <= N; ++k) {
    const ReferencePoint& r = reference[static_cast<std::size_t>(k)];
    const Eigen::Vector3d rp = R_yaw.transpose() * r.position, rv = R_yaw.transpose() * r.velocity;
    const Eigen::Vector3d ra = R_yaw.transpose() * r.acceleration;
    // The attitude that produces the reference acceleration, as the attitude state's reference.
    rx.segment(3 * (k - 1), 3) << rp.x(), rv.x(), (ra.x() + options_.drag_per_s * rv.x()) / g;
    ry.segment(3 * (k - 1), 3) << rp.y(), rv.y(), (ra.y() + options_.drag_per_s * rv.y()) / g;
    rz.segment(2 * (k - 1), 2) << rp.z(), rv.z();
  }
  // The lateral states are the horizontal accelerations (over g) the current tilt gives
  // at the current vertical specific force f_z (the last command's): a_x = f_z·tan θ,
  // a_y = −f_z·tan φ / cos θ.
  const double f_z = vertical_specific_force_;
  Eigen::VectorXd x0(3), y0(3), z0(2);
  x0 << p.x(), v.x(), f_z * std::tan(pitch) / g;
  y0 << p.y(), v.y(), -f_z * std::tan(roll) / std::cos(pitch) / g;
  z0 << p.z(), v.z();
  const double accel_x = g * solve_axis(x_, x0, rx, ux, report);
  const double accel_y = g * solve_axis(y_, y0, ry, uy, report);
  const double delta_thrust = solve_axis(z_, z0, rz, uz, report);
  vertical_specific_force_ = std::max(g + delta_thrust / options_.mass_kg, kMinVerticalShare * g);
  return command_for(accel_x, accel_y, vertical_specific_force_, reference[0].yaw, options_);
}

}  // namespace canopy::mpc
