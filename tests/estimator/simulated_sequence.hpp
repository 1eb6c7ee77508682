// A stereo + IMU sequence through the simulated forest, for the estimator's tests and
// benchmark: a smooth figure-eight (or a nearly straight line, which never revisits a
// place, or out and back) at `altitude_m` ± 0.3 m, starting at rest (static
// initialisation), IMU from the exact motion through the simulator's noise model, stereo
// frames rendered by the simulator on demand. Trunks within 1.5 m of the path are left out.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <vector>

#include "canopy/estimator/vio/imu_preintegration.hpp"
#include "canopy/estimator/vio/stereo_frontend.hpp"
#include "canopy/sim/stereo_camera.hpp"
#include "canopy/sim/world.hpp"

namespace canopy::estimator::vio::test {

enum class SequencePath {
  figure_eight,  // 28 × 18 m, a lap every ~100 m: every lap revisits the last
  straight,      // along +x from x = -100 m, swaying ±0.5 m sideways: no place seen twice
  // 50 m along +x, a U-turn, 50 m back 5 m to the side, a U-turn (~46 s a lap at
  // cruise): the way back sees the places of the way out from their far side
  out_and_back,
};

struct SequenceOptions {
  SequencePath path = SequencePath::figure_eight;
  double duration_s = 20;
  double rest_s = 1.0;      // at rest first
  double speed_mps = 2.5;   // cruise, reached after a 2 s ramp
  double altitude_m = 1.5;  // of the path's mean height above the ground
  double camera_rate_hz = 15;
  double imu_rate_hz = 200;
  int width = 640, height = 480;
  double focal_px = 380;
  double trees_per_hectare = 378;
  std::uint64_t seed = 1;
};

// The sequence at the simulator's forward rig resolution (320 x 240, f = 190 px), as the
// forest missions fly it.
SequenceOptions mission_camera_options(double duration_s, std::uint64_t forest_seed = 1);

class SimulatedSequence {
 public:
  explicit SimulatedSequence(const SequenceOptions& options);

  Eigen::Isometry3d T_WS(double t) const;
  double distance_m(double t0, double t1) const;  // path length flown
  const std::vector<ImuMeasurement>& imu() const { return imu_; }
  const std::vector<std::int64_t>& frame_stamps() const { return frame_stamps_; }
  sim::StereoImages render(std::size_t frame) const;

  StereoCamera camera() const;
  const Eigen::Isometry3d& T_SC() const { return rig_.T_SC1; }
  ImuNoiseParameters imu_noise() const;
  const SequenceOptions& options() const { return options_; }

 private:
  double path_parameter(double t) const;
  Eigen::Vector3d position(double u) const;

  SequenceOptions options_;
  double angular_rate_ = 0;  // of the path parameter at cruise [rad/s]
  sim::StereoRig rig_;
  std::shared_ptr<const sim::World> world_;
  std::vector<ImuMeasurement> imu_;
  std::vector<std::int64_t> frame_stamps_;
};

}  // namespace canopy::estimator::vio::test
