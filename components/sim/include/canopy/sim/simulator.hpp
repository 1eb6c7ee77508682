// The forest simulator's clock: physics at a fixed rate (integrated to exact event
// times), IMU, ground truth and camera events at their own rates, and collision
// bookkeeping. The owner of the sim clock calls advance_to(t) with t = the previous
// next_event_ns(), publishes the returned events (all stamped t) and goes on.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "canopy/sim/imu.hpp"
#include "canopy/sim/quadrotor.hpp"
#include "canopy/sim/stereo_camera.hpp"
#include "canopy/sim/world.hpp"

namespace canopy::sim {

struct SimulatorOptions {
  ForestOptions forest;
  QuadrotorParams vehicle;
  ImuNoise imu;
  StereoRig camera;
  RenderOptions render;
  double physics_rate_hz = 1000.0;  // >= 500
  double imu_rate_hz = 200.0;
  double truth_rate_hz = 100.0;
  double camera_rate_hz = 15.0;
  double collision_radius_m = 0.25;
  // Without a new command for this long (after the first), the flight controller brakes
  // to a hover (failsafe.hpp); 0: it holds the last command forever.
  double command_timeout_s = 0.5;
  Eigen::Vector3d start_position = Eigen::Vector3d(0, 0, 1.5);
  double start_yaw_rad = 0.0;
  std::uint64_t seed = 1;  // IMU noise and pixel noise (the forest has its own seed)
  bool IsValid(std::string* error) const;
};

struct ContactEvent {
  Eigen::Vector3d position;
  std::string with;  // "ground" or "tree <index>"
};

struct SimulatorEvents {
  std::int64_t time_ns = 0;
  std::optional<ImuSample> imu;
  std::optional<QuadrotorState> truth;
  std::optional<Eigen::Isometry3d> camera_pose;  // T_WS to render a stereo frame from
  std::uint64_t camera_frame = 0;                // frame counter (render seed)
  std::optional<ContactEvent> new_contact;
  bool failsafe_began = false;  // the commands stopped: braking to a hover from now on
};

class Simulator {
 public:
  explicit Simulator(const SimulatorOptions& options);

  // Integrates to `time_ns` (>= the current time) holding the current command and
  // returns what happens at that time.
  SimulatorEvents advance_to(std::int64_t time_ns);
  std::int64_t next_event_ns() const;
  void set_command(const AttitudeThrustCommand& command);
  // True while the failsafe brakes (no command for command_timeout_s).
  bool in_failsafe() const { return failsafe_; }

  const World& world() const { return *world_; }
  std::shared_ptr<const World> shared_world() const { return world_; }
  const Quadrotor& vehicle() const { return vehicle_; }
  const ImuModel& imu() const { return imu_; }
  std::uint32_t collisions() const { return collisions_; }
  bool in_contact() const { return in_contact_; }
  const std::optional<ContactEvent>& last_contact() const { return last_contact_; }
  const SimulatorOptions& options() const { return options_; }

 private:
  static std::int64_t period_ns(double rate_hz) { return static_cast<std::int64_t>(1e9 / rate_hz + 0.5); }

  SimulatorOptions options_;
  std::shared_ptr<const World> world_;
  Quadrotor vehicle_;
  ImuModel imu_;
  AttitudeThrustCommand command_;
  std::optional<std::int64_t> last_command_ns_;  // none before the first command
  bool failsafe_ = false;
  double failsafe_heading_rad_ = 0;  // held while braking
  std::int64_t now_ns_ = 0;
  std::uint64_t imu_count_ = 0, truth_count_ = 0, camera_count_ = 0;
  std::uint32_t collisions_ = 0;
  bool in_contact_ = false;
  std::optional<ContactEvent> last_contact_;
};

}  // namespace canopy::sim
