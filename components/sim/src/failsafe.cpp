#include "canopy/sim/failsafe.hpp"

#include <algorithm>
#include <cmath>

namespace canopy::sim {

double heading_of(const Eigen::Quaterniond& attitude) {
  const Eigen::Vector3d x = attitude * Eigen::Vector3d::UnitX();
  return std::atan2(x.y(), x.x());
}

AttitudeThrustCommand braking_command(const QuadrotorState& state, const QuadrotorParams& vehicle,
                                      double yaw_rad, double max_accel_mps2) {
  constexpr double kVelocityGain = 1.5;  // [1/s]: a first-order stop within about 2 s
  Eigen::Vector3d accel = -kVelocityGain * state.velocity;
  const double horizontal = accel.head<2>().norm();
  if (horizontal > max_accel_mps2) accel.head<2>() *= max_accel_mps2 / horizontal;
  const Eigen::Vector3d specific_force = accel + Eigen::Vector3d(0, 0, vehicle.gravity_mps2);
  const Eigen::Vector3d z_body = specific_force.normalized();
  // Body x points along the heading, tilted with the thrust axis.
  const Eigen::Vector3d forward(std::cos(yaw_rad), std::sin(yaw_rad), 0);
  const Eigen::Vector3d y_body = z_body.cross(forward).normalized();
  Eigen::Matrix3d R;
  R.col(0) = y_body.cross(z_body);
  R.col(1) = y_body;
  R.col(2) = z_body;
  const double thrust = std::min(vehicle.mass_kg * specific_force.norm(), vehicle.max_thrust_n);
  return {Eigen::Quaterniond(R).normalized(), thrust};
}

}  // namespace canopy::sim
