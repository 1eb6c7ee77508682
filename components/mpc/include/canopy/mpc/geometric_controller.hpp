// Geometric tracking on SE(3), after Lee, Leok and McClamroch (CDC 2010): the desired
// force F = m(−kp·e_p − kv·e_v + g·e3 + a_ref) gives the desired thrust axis, the
// reference yaw completes the desired attitude, and the thrust is F along the current
// thrust axis. The tilt is limited like the MPC's. Output: the same AttitudeCommand,
// so `control.geometric` and `mpc.linear` can be swapped in a graph.
#pragma once

#include <string>

#include "canopy/mpc/linear_mpc.hpp"

namespace canopy::mpc {

struct GeometricControllerOptions {
  double mass_kg = 1.5;
  double gravity_mps2 = 9.81;
  double position_gain = 6.0;  // kp [1/s²]
  double velocity_gain = 4.0;  // kv [1/s]
  double max_tilt_deg = 25.0;
  double min_thrust_n = 2.0, max_thrust_n = 30.0;
  bool IsValid(std::string* error) const;
  template <class Visit>
  void visit_fields(Visit&& visit) {
    visit_vehicle_fields(*this, visit);
    visit(field("position_gain", position_gain, "kp [1/s^2]", Bounds::range(0.01, 100)));
    visit(field("velocity_gain", velocity_gain, "kv [1/s]", Bounds::range(0.01, 100)));
  }
};

AttitudeCommand geometric_control(const GeometricControllerOptions& options, const VehicleState& state,
                                  const ReferencePoint& reference);

}  // namespace canopy::mpc
