#include "canopy/mpc/geometric_controller.hpp"

#include <cmath>

namespace canopy::mpc {

bool GeometricControllerOptions::IsValid(std::string* error) const {
  const auto fail = [error](const char* what, auto... values) {
    return invalid(error, "GeometricControllerOptions: ", what, ", got ", values...);
  };
  if (!(mass_kg > 0)) return fail("mass_kg must be > 0", mass_kg);
  if (!(gravity_mps2 > 0)) return fail("gravity_mps2 must be > 0", gravity_mps2);
  if (!(position_gain > 0)) return fail("position_gain must be > 0", position_gain);
  if (!(velocity_gain > 0)) return fail("velocity_gain must be > 0", velocity_gain);
  if (!(max_tilt_deg > 0 && max_tilt_deg < 80)) return fail("max_tilt_deg must be in (0, 80)", max_tilt_deg);
  if (!(min_thrust_n >= 0)) return fail("min_thrust_n must be >= 0", min_thrust_n);
  if (!(max_thrust_n > mass_kg * gravity_mps2))
    return fail("max_thrust_n must be above the hover thrust m·g", max_thrust_n,
                " N for m·g = ", mass_kg * gravity_mps2, " N");
  return true;
}

AttitudeCommand geometric_control(const GeometricControllerOptions& o, const VehicleState& state,
                                  const ReferencePoint& reference) {
  const Eigen::Vector3d e_p = state.position - reference.position, e_v = state.velocity - reference.velocity;
  Eigen::Vector3d force = o.mass_kg * (-o.position_gain * e_p - o.velocity_gain * e_v +
                                       reference.acceleration + Eigen::Vector3d(0, 0, o.gravity_mps2));
  // Keep some lift and limit the tilt: scale the horizontal part down when needed.
  force.z() = std::max(force.z(), 0.2 * o.mass_kg * o.gravity_mps2);
  const double max_horizontal = force.z() * std::tan(o.max_tilt_deg * M_PI / 180.0);
  const double horizontal = force.head<2>().norm();
  if (horizontal > max_horizontal) force.head<2>() *= max_horizontal / horizontal;
  const Eigen::Vector3d b3 = force.normalized();
  const Eigen::Vector3d heading(std::cos(reference.yaw), std::sin(reference.yaw), 0);
  const Eigen::Vector3d b2 = b3.cross(heading).normalized();
  const Eigen::Vector3d b1 = b2.cross(b3);
  Eigen::Matrix3d R_desired;
  R_desired << b1, b2, b3;
  // As ZYX angles, for the shared command type.
  AttitudeCommand command;
  const EulerZYX angles = euler_zyx(R_desired);
  command.roll = angles.roll;
  command.pitch = angles.pitch;
  command.yaw = angles.yaw;
  const Eigen::Vector3d current_axis = state.attitude.normalized() * Eigen::Vector3d::UnitZ();
  command.thrust_n = std::clamp(force.dot(current_axis), o.min_thrust_n, o.max_thrust_n);
  return command;
}

}  // namespace canopy::mpc
