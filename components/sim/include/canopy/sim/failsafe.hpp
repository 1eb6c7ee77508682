// The simulated flight controller's failsafe when its commands stop (PX4's offboard
// loss → Hold): it brakes to a hover where it is, from its own state estimate (here the
// true state), instead of holding the last attitude and thrust forever.
#pragma once

#include "canopy/sim/quadrotor.hpp"

namespace canopy::sim {

// Attitude and thrust that bring the velocity to zero (decelerating at most
// `max_accel_mps2` sideways) and hold the height, at heading `yaw_rad` (e.g. the one the
// vehicle had when its commands stopped).
AttitudeThrustCommand braking_command(const QuadrotorState& state, const QuadrotorParams& vehicle,
                                      double yaw_rad, double max_accel_mps2 = 3.0);

// The heading of an attitude: the direction of its x axis in the horizontal plane [rad].
double heading_of(const Eigen::Quaterniond& attitude);

}  // namespace canopy::sim
