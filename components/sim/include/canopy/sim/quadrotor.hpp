// Rigid-body quadrotor with a PX4-like inner loop. Input: desired attitude q_WS and
// collective thrust. A proportional attitude controller gives body-rate setpoints
// (PX4's MC_*_P), a proportional rate controller with gyroscopic compensation gives
// torques; thrust and torques reach the airframe through a first-order motor lag.
// Linear drag acts on the velocity relative to the wind. Integration: semi-implicit
// Euler (rates, attitude, then velocity, position) at the caller's step, ≥ 500 Hz.
// Frames: W world (z up), S body (x forward, y left, z up).
#pragma once

#include <Eigen/Geometry>
#include <string>

#include "canopy/fields.hpp"

namespace canopy::sim {

struct QuadrotorParams {
  double mass_kg = 1.5;  // S500-class frame with battery
  Eigen::Vector3d inertia_kgm2 = Eigen::Vector3d(0.029, 0.029, 0.055);
  double max_thrust_n = 30.0;  // thrust-to-weight about 2
  double motor_time_constant_s = 0.03;
  double linear_drag_ns_per_m = 0.25;  // force = -drag · (v - wind)
  Eigen::Vector3d wind_mps = Eigen::Vector3d::Zero();
  double attitude_gain = 6.5;        // [1/s], like PX4 MC_ROLL_P
  double rate_gain = 25.0;           // [1/s]
  double max_body_rate_radps = 3.8;  // PX4's 220 °/s
  double gravity_mps2 = 9.81;
  bool IsValid(std::string* error) const;
  template <class Visit>
  void visit_fields(Visit&& visit) {
    visit(field("mass_kg", mass_kg, "vehicle mass [kg]", Bounds::range(0.05, 50)));
    visit(field("inertia_kgm2", inertia_kgm2, "principal moments of inertia [kg m^2]",
                Bounds::range(1e-6, 100)));
    visit(field("max_thrust_n", max_thrust_n, "largest collective thrust [N]", Bounds::range(0.1, 2000)));
    visit(field("motor_time_constant_s", motor_time_constant_s, "first-order motor response [s]",
                Bounds::range(0, 1)));
    visit(
        field("drag_ns_per_m", linear_drag_ns_per_m, "linear drag coefficient [N s/m]", Bounds::at_least(0)));
    visit(field("wind_mps", wind_mps, "wind velocity in W [m/s]", Bounds::range(-100, 100)));
    visit(field("attitude_gain", attitude_gain, "attitude loop gain [1/s] (PX4's MC_ROLL_P)",
                Bounds::range(0.01, 100)));
    visit(field("rate_gain", rate_gain, "body-rate loop gain [1/s]", Bounds::range(0.01, 1000)));
    visit(field("max_body_rate_radps", max_body_rate_radps, "largest commanded body rate [rad/s]",
                Bounds::range(0.01, 100)));
    visit(field("gravity_mps2", gravity_mps2, "gravity [m/s^2]", Bounds::range(0.1, 100)));
  }
};

struct QuadrotorState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();            // of S in W [m]
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();            // in W [m/s]
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // q_WS
  Eigen::Vector3d body_rate = Eigen::Vector3d::Zero();           // of S, in S [rad/s]
  double thrust_n = 0;                                           // after the motor lag
  Eigen::Vector3d torque_nm = Eigen::Vector3d::Zero();           // after the motor lag, in S
};

struct AttitudeThrustCommand {
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // desired q_WS
  double thrust_n = 0;
};

class Quadrotor {
 public:
  Quadrotor(const QuadrotorParams& params, const QuadrotorState& initial);

  void step(const AttitudeThrustCommand& command, double dt);
  const QuadrotorState& state() const { return state_; }
  const QuadrotorParams& params() const { return params_; }
  double hover_thrust_n() const { return params_.mass_kg * params_.gravity_mps2; }
  // What an ideal accelerometer in S reads now: (thrust + drag) / m, in S [m/s²].
  Eigen::Vector3d specific_force_body() const;

 private:
  QuadrotorParams params_;
  QuadrotorState state_;
};

}  // namespace canopy::sim
