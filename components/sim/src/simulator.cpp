#include "canopy/sim/simulator.hpp"

#include <algorithm>
#include <stdexcept>

#include "canopy/sim/failsafe.hpp"

namespace canopy::sim {

bool SimulatorOptions::IsValid(std::string* error) const {
  const auto fail = [error](const auto&... parts) { return invalid(error, "SimulatorOptions: ", parts...); };
  if (!forest.IsValid(error) || !vehicle.IsValid(error) || !imu.IsValid(error) ||
      !camera.camera.IsValid(error) || !render.IsValid(error)) {
    return false;
  }
  if (!(physics_rate_hz >= 500)) return fail("physics_rate_hz must be >= 500, got ", physics_rate_hz);
  for (const auto& [name, rate] : {std::pair{"imu_rate_hz", imu_rate_hz},
                                   {"truth_rate_hz", truth_rate_hz},
                                   {"camera_rate_hz", camera_rate_hz}})
    if (!(rate > 0)) return fail(name, " must be > 0, got ", rate);
  if (!(collision_radius_m > 0)) return fail("collision_radius_m must be > 0, got ", collision_radius_m);
  if (!(camera.baseline_m > 0)) return fail("camera.baseline_m must be > 0, got ", camera.baseline_m);
  if (!(command_timeout_s >= 0))
    return fail("command_timeout_s must be >= 0 (0: never), got ", command_timeout_s);
  return true;
}

namespace {

QuadrotorState start_state(const SimulatorOptions& o) {
  QuadrotorState s;
  s.position = o.start_position;
  s.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(o.start_yaw_rad, Eigen::Vector3d::UnitZ()));
  s.thrust_n = o.vehicle.mass_kg * o.vehicle.gravity_mps2;  // starts hovering
  return s;
}

SimulatorOptions checked(const SimulatorOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  return options;
}

}  // namespace

Simulator::Simulator(const SimulatorOptions& options)
    : options_(checked(options)),
      world_(std::make_shared<const World>(generate_forest(options.forest))),
      vehicle_(options.vehicle, start_state(options)),
      imu_(options.imu, options.imu_rate_hz, options.seed) {
  command_ = AttitudeThrustCommand{vehicle_.state().attitude, vehicle_.hover_thrust_n()};
}

std::int64_t Simulator::next_event_ns() const {
  // The next multiple of each sensor period strictly after now.
  std::int64_t next = INT64_MAX;
  for (const double rate : {options_.imu_rate_hz, options_.truth_rate_hz, options_.camera_rate_hz}) {
    const std::int64_t period = period_ns(rate);
    next = std::min(next, (now_ns_ / period + 1) * period);
  }
  return next;
}

void Simulator::set_command(const AttitudeThrustCommand& command) {
  command_ = command;
  last_command_ns_ = now_ns_;
  failsafe_ = false;
}

SimulatorEvents Simulator::advance_to(std::int64_t time_ns) {
  if (time_ns < now_ns_) throw std::invalid_argument("Simulator::advance_to: time goes backwards");
  const std::int64_t physics_step = period_ns(options_.physics_rate_hz);
  const auto timeout_ns = static_cast<std::int64_t>(options_.command_timeout_s * 1e9);
  SimulatorEvents events;
  while (now_ns_ < time_ns) {
    if (!failsafe_ && timeout_ns > 0 && last_command_ns_ && now_ns_ - *last_command_ns_ > timeout_ns) {
      failsafe_ = true;
      failsafe_heading_rad_ = heading_of(vehicle_.state().attitude);
      events.failsafe_began = true;
    }
    const std::int64_t dt = std::min(physics_step, time_ns - now_ns_);
    vehicle_.step(
        failsafe_ ? braking_command(vehicle_.state(), options_.vehicle, failsafe_heading_rad_) : command_,
        static_cast<double>(dt) * 1e-9);
    now_ns_ += dt;
  }
  events.time_ns = now_ns_;
  const auto contact = world_->sphere_contact(vehicle_.state().position, options_.collision_radius_m);
  if (contact && !in_contact_) {
    ++collisions_;
    last_contact_ = ContactEvent{vehicle_.state().position, contact->surface == Surface::ground
                                                                ? std::string("ground")
                                                                : "tree " + std::to_string(contact->tree)};
    events.new_contact = last_contact_;
  }
  in_contact_ = contact.has_value();
  auto due = [&](double rate, std::uint64_t& count) {
    if (now_ns_ % period_ns(rate) != 0) return false;
    ++count;
    return true;
  };
  if (due(options_.imu_rate_hz, imu_count_)) {
    events.imu = imu_.measure(vehicle_.state().body_rate, vehicle_.specific_force_body());
  }
  if (due(options_.truth_rate_hz, truth_count_)) events.truth = vehicle_.state();
  if (due(options_.camera_rate_hz, camera_count_)) {
    Eigen::Isometry3d T_WS = Eigen::Isometry3d::Identity();
    T_WS.linear() = vehicle_.state().attitude.toRotationMatrix();
    T_WS.translation() = vehicle_.state().position;
    events.camera_pose = T_WS;
    events.camera_frame = camera_count_;
  }
  return events;
}

}  // namespace canopy::sim
