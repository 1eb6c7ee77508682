// Linear model predictive control of a multicopter about hover, after Tzoumanikas
// et al. (JFR 2019). In the yaw-aligned frame the dynamics separate per axis:
//   x: [p, v, θ]  v̇ = g·θ − d·v,   θ̇ = (k·θ_ref − θ)/τ    (input θ_ref, pitch)
//   y: [p, v, φ'] the same with φ' = −φ                      (input −φ_ref, roll)
//   z: [p, v]     v̇ = δT/m − d·v                           (input δT = thrust − m·g)
// each discretised exactly (matrix exponential) at step Ts. Every step solves, per
// axis, a box-constrained QP over the horizon (tilt and thrust limits), warm-started
// from the previous solution shifted by one step. The reference's acceleration is fed
// forward (as attitude and thrust references). Yaw is commanded from the reference.
// A speed limit governs the reference: a vehicle lagging behind it along its direction
// of travel gets the reference delayed by the lag instead of chasing it (a reference at
// the limit cannot be caught up within it; chasing it made the vehicle overshoot when the
// reference braked); what remains is closed at the limit at most — each governed
// position lies within one step at the limit of the previous one, the first at the
// vehicle — and reference velocities are capped, so catching up with a reference that
// ran ahead or aside (after a correction or a new plan) never asks for more than the
// limit.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace canopy::mpc {

// Exact zero-order-hold discretisation of ẋ = A x + B u over Ts: exp([[A, B], [0, 0]]·Ts).
struct DiscreteModel {
  Eigen::MatrixXd A, B;
};
DiscreteModel discretize_zoh(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double step_s);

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
  double max_speed_mps = 0;  // 0: no speed limit

  bool IsValid(std::string* error) const;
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

// The reference as a vehicle at `position` can follow it at `max_speed` (see above).
std::vector<ReferencePoint> speed_governed(const std::vector<ReferencePoint>& reference,
                                           const Eigen::Vector3d& position, double max_speed, double step_s);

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
};

}  // namespace canopy::mpc
