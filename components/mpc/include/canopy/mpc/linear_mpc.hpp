// Linear model predictive control of a multicopter about hover, after Tzoumanikas
// et al. (JFR 2019). In the yaw-aligned frame the dynamics separate per axis:
//   x: [p, v, α]  v̇ = g·α − d·v,   α̇ = (k·α_ref − α)/τ    (input α_ref)
//   y: [p, v, β]  the same                                  (input β_ref)
//   z: [p, v]     v̇ = δT/m − d·v                           (input δT = thrust − m·g)
// where α, β are the horizontal accelerations over g that the tilt gives (tan θ and
// −tan φ at hover). Commands are the attitude and thrust of that specific force with
// the vertical part g + δT/m, so a climb while tilted adds no horizontal acceleration
// (the small-angle model v̇ = g·θ, which ignores the thrust, let a climb push the
// vehicle forward). Each axis is discretised exactly (matrix exponential) at step Ts.
// Every step solves, per axis, a box-constrained QP over the horizon (tilt and thrust
// limits), warm-started from the previous solution shifted by one step. The reference's
// acceleration is fed forward (as attitude and thrust references). Yaw is commanded
// from the reference.
// A speed limit governs the reference: a vehicle lagging behind it along its direction
// of travel gets the reference delayed by the lag instead of chasing it (a reference at
// the limit cannot be caught up within it; chasing it made the vehicle overshoot when the
// reference braked), a delay taken back gradually where the reference stays slower than
// the limit over the horizon, at a quarter of the speed it leaves at most; what remains
// (an offset aside, a reference that jumped after a correction or a new plan) is closed
// by a pursuit a vehicle at the limit can fly — from the vehicle's position and velocity,
// at most the limit, the velocity turning by at most max_accel — and reference velocities
// are capped.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "canopy/fields.hpp"

namespace canopy::mpc {

// Exact zero-order-hold discretisation of ẋ = A x + B u over Ts: exp([[A, B], [0, 0]]·Ts).
struct DiscreteModel {
  Eigen::MatrixXd A, B;
};
DiscreteModel discretize_zoh(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double step_s);

// The vehicle's fields that both controllers' options have.
template <class Options, class Visit>
void visit_vehicle_fields(Options& o, Visit& visit) {
  visit(field("mass_kg", o.mass_kg, "vehicle mass [kg]", Bounds::range(0.05, 50)));
  visit(field("gravity_mps2", o.gravity_mps2, "gravity [m/s^2]", Bounds::range(0.1, 100)));
  visit(field("max_tilt_deg", o.max_tilt_deg, "largest commanded roll/pitch [deg]", Bounds::range(1, 60)));
  visit(field("min_thrust_n", o.min_thrust_n, "smallest commanded thrust [N]", Bounds::at_least(0)));
  visit(field("max_thrust_n", o.max_thrust_n, "largest commanded thrust [N]", Bounds::at_least(0.1)));
}

struct LinearMpcOptions {
  int horizon = 20;      // steps
  double step_s = 0.05;  // Ts [s]
  double mass_kg = 1.5;
  double gravity_mps2 = 9.81;
  double drag_per_s = 0.17;                // d = linear drag / mass
  double attitude_time_constant_s = 0.16;  // τ of the attitude loop's response
  double attitude_gain = 1.0;              // k
  double max_tilt_deg = 25.0;
  double min_thrust_n = 2.0;
  double max_thrust_n = 30.0;
  // Weights: position and velocity errors, attitude away from its reference, inputs.
  double weight_position = 10.0, weight_velocity = 1.0, weight_attitude = 0.5, weight_tilt_input = 2.0;
  double weight_height = 20.0, weight_climb = 2.0, weight_thrust = 0.02;
  double max_speed_mps = 0;     // 0: no speed limit
  double max_accel_mps2 = 3.0;  // how fast the speed limit's pursuit turns its velocity

  bool IsValid(std::string* error) const;
  template <class Visit>
  void visit_fields(Visit&& visit) {
    visit_vehicle_fields(*this, visit);
    visit(field("horizon", horizon, "prediction steps", Bounds::range(1, 200)));
    visit(field("step_s", step_s, "prediction step Ts [s]", Bounds::range(0.005, 1)));
    visit(field("drag_per_s", drag_per_s, "linear drag / mass [1/s]", Bounds::range(0, 10)));
    visit(field("attitude_time_constant_s", attitude_time_constant_s, "first-order attitude response τ [s]",
                Bounds::range(0.01, 2)));
    visit(field("attitude_gain", attitude_gain, "gain k of the attitude response", Bounds::range(0.01, 10)));
    visit(field("weight.position", weight_position, "horizontal position error", Bounds::at_least(0)));
    visit(field("weight.velocity", weight_velocity, "horizontal velocity error", Bounds::at_least(0)));
    visit(field("weight.attitude", weight_attitude, "tilt away from its reference", Bounds::at_least(0)));
    visit(field("weight.tilt_input", weight_tilt_input, "tilt input away from feed-forward",
                Bounds::at_least(1e-6)));
    visit(field("weight.height", weight_height, "height error", Bounds::at_least(0)));
    visit(field("weight.climb", weight_climb, "vertical velocity error", Bounds::at_least(0)));
    visit(field("weight.thrust", weight_thrust, "thrust away from feed-forward", Bounds::at_least(1e-6)));
    visit(field("max_speed_mps", max_speed_mps,
                "speed limit of the governed reference [m/s] (the planner's v_max; 0: none)",
                Bounds::at_least(0)));
    visit(field("max_accel_mps2", max_accel_mps2,
                "how fast the speed limit's pursuit of a jumped reference turns [m/s^2]",
                Bounds::range(0.01, 30)));
  }
};

// One reference sample (world frame W).
struct ReferencePoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
  double yaw = 0;
};

struct VehicleState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();            // of S in W
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();            // in W
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // q_WS
};

// ZYX Euler angles of a rotation R = Rz(yaw)·Ry(pitch)·Rx(roll) [rad].
struct EulerZYX {
  double roll = 0, pitch = 0, yaw = 0;
};
EulerZYX euler_zyx(const Eigen::Matrix3d& R);

struct AttitudeCommand {
  double roll = 0, pitch = 0, yaw = 0;  // ZYX Euler angles of the desired q_WS [rad]
  double thrust_n = 0;
  Eigen::Quaterniond attitude() const;
};

struct MpcReport {
  bool converged = true;  // every axis' QP met its KKT tolerance
  int iterations = 0;     // summed over the axes
};

struct SpeedLimit {
  double speed_mps = 0;
  double accel_mps2 = 0;
};
// The reference as a vehicle at `position` with `velocity` can follow it within the
// limit (see above).
std::vector<ReferencePoint> speed_governed(const std::vector<ReferencePoint>& reference,
                                           const Eigen::Vector3d& position, const Eigen::Vector3d& velocity,
                                           const SpeedLimit& limit, double step_s);

class LinearMpc {
 public:
  explicit LinearMpc(const LinearMpcOptions& options);

  // `reference` holds horizon + 1 samples, at t = 0, Ts, …, N·Ts from now.
  AttitudeCommand solve(const VehicleState& state, const std::vector<ReferencePoint>& reference,
                        MpcReport* report = nullptr);
  // Forget the warm start (e.g. after a long pause).
  void reset();
  const LinearMpcOptions& options() const { return options_; }

 private:
  struct Axis {
    Eigen::MatrixXd A, B;   // discrete model
    Eigen::MatrixXd Phi;    // stacked A^k, k = 1..N
    Eigen::MatrixXd Gamma;  // stacked input response
    Eigen::MatrixXd H;      // constant Hessian
    Eigen::MatrixXd GammaTQ;
    double input_weight = 0;
    Eigen::VectorXd lo, hi;
    Eigen::VectorXd warm;
  };
  Axis make_axis(const Eigen::MatrixXd& A_c, const Eigen::MatrixXd& B_c, const Eigen::VectorXd& weights,
                 double input_weight, double lo, double hi) const;
  // Inputs are penalised by their distance from `input_reference` (the feed-forward).
  double solve_axis(Axis& axis, const Eigen::VectorXd& x0, const Eigen::VectorXd& reference,
                    const Eigen::VectorXd& input_reference, MpcReport* report);

  LinearMpcOptions options_;
  Axis x_, y_, z_;
  double vertical_specific_force_;  // of the last command [m/s²]
};

}  // namespace canopy::mpc
