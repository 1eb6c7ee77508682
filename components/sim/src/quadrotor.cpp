#include "canopy/sim/quadrotor.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace canopy::sim {

bool QuadrotorParams::IsValid(std::string* error) const {
  const auto fail = [error](const char* what, auto... values) {
    return invalid(error, "QuadrotorParams: ", what, ", got ", values...);
  };
  if (!(mass_kg > 0)) return fail("mass_kg must be > 0", mass_kg);
  if (!(inertia_kgm2.minCoeff() > 0))
    return fail("inertia_kgm2 must be > 0 on every axis", inertia_kgm2.transpose());
  if (!(max_thrust_n > mass_kg * gravity_mps2))
    return fail("max_thrust_n must exceed the weight m·g (it could not hover)", max_thrust_n,
                " N for m·g = ", mass_kg * gravity_mps2, " N");
  if (!(motor_time_constant_s >= 0)) return fail("motor_time_constant_s must be >= 0", motor_time_constant_s);
  if (!(linear_drag_ns_per_m >= 0)) return fail("linear_drag_ns_per_m must be >= 0", linear_drag_ns_per_m);
  if (!(attitude_gain > 0)) return fail("attitude_gain must be > 0", attitude_gain);
  if (!(rate_gain > 0)) return fail("rate_gain must be > 0", rate_gain);
  if (!(max_body_rate_radps > 0)) return fail("max_body_rate_radps must be > 0", max_body_rate_radps);
  return true;
}

Quadrotor::Quadrotor(const QuadrotorParams& params, const QuadrotorState& initial)
    : params_(params), state_(initial) {
  std::string error;
  if (!params.IsValid(&error)) throw std::invalid_argument(error);
  state_.attitude.normalize();
}

Eigen::Vector3d Quadrotor::specific_force_body() const {
  const Eigen::Vector3d drag_w = -params_.linear_drag_ns_per_m * (state_.velocity - params_.wind_mps);
  return (Eigen::Vector3d(0, 0, state_.thrust_n) + state_.attitude.conjugate() * drag_w) / params_.mass_kg;
}

void Quadrotor::step(const AttitudeThrustCommand& command, double dt) {
  if (!(dt > 0)) throw std::invalid_argument("Quadrotor::step needs dt > 0");
  const Eigen::Vector3d J = params_.inertia_kgm2;
  auto& s = state_;
  // Attitude loop: error rotation from the current to the desired attitude, in S.
  Eigen::Quaterniond error = s.attitude.conjugate() * command.attitude.normalized();
  if (error.w() < 0) error.coeffs() = -error.coeffs();  // the short way round
  Eigen::Vector3d rate_setpoint = 2.0 * params_.attitude_gain * error.vec();
  rate_setpoint = rate_setpoint.cwiseMax(-params_.max_body_rate_radps).cwiseMin(params_.max_body_rate_radps);
  // Rate loop with gyroscopic compensation.
  const Eigen::Vector3d Jw = J.cwiseProduct(s.body_rate);
  const Eigen::Vector3d torque_command =
      J.cwiseProduct(params_.rate_gain * (rate_setpoint - s.body_rate)) + s.body_rate.cross(Jw);
  const double thrust_command = std::clamp(command.thrust_n, 0.0, params_.max_thrust_n);
  // First-order motor lag, exact for a step held over dt.
  const double blend =
      params_.motor_time_constant_s > 0 ? 1.0 - std::exp(-dt / params_.motor_time_constant_s) : 1.0;
  s.thrust_n += blend * (thrust_command - s.thrust_n);
  s.torque_nm += blend * (torque_command - s.torque_nm);
  // Rotation: rates first, then the attitude with the new rates.
  s.body_rate += (s.torque_nm - s.body_rate.cross(J.cwiseProduct(s.body_rate))).cwiseQuotient(J) * dt;
  const Eigen::Vector3d angle = s.body_rate * dt;
  if (angle.norm() > 0)
    s.attitude = s.attitude * Eigen::Quaterniond(Eigen::AngleAxisd(angle.norm(), angle.normalized()));
  s.attitude.normalize();
  // Translation: velocity first, then the position with the new velocity.
  const Eigen::Vector3d acceleration =
      s.attitude * specific_force_body() - Eigen::Vector3d(0, 0, params_.gravity_mps2);
  s.velocity += acceleration * dt;
  s.position += s.velocity * dt;
}

}  // namespace canopy::sim
