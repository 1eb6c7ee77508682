#include "simulated_sequence.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "canopy/estimator/vio/so3.hpp"
#include "canopy/sim/forest.hpp"
#include "canopy/sim/imu.hpp"

namespace canopy::estimator::vio::test {

namespace {
constexpr double kA = 14, kB = 18;        // figure-eight half-extents [m]
constexpr double kStraightMPerRad = 8.0;  // the straight path's length per unit of u
constexpr double kStraightStartX = -100;
constexpr double kLegM = 50, kTurnRadiusM = 2.5;  // out and back
constexpr double kRamp_s = 2.0;

// Out along y = 0 from x = -kLegM / 2, back along y = 2 r; u in [0, 2 pi) is a lap.
Eigen::Vector2d out_and_back(double u) {
  const double r = kTurnRadiusM, turn = std::numbers::pi * r;
  const double lap = 2 * kLegM + 2 * turn;
  double s = std::fmod(u / (2 * std::numbers::pi) * lap, lap);
  if (s < 0) s += lap;
  const double x0 = -kLegM / 2, x1 = kLegM / 2;
  if (s < kLegM) return {x0 + s, 0};
  if (s < kLegM + turn) {
    const double a = (s - kLegM) / r;
    return {x1 + r * std::sin(a), r - r * std::cos(a)};
  }
  if (s < 2 * kLegM + turn) return {x1 - (s - kLegM - turn), 2 * r};
  const double a = (s - 2 * kLegM - turn) / r;
  return {x0 - r * std::sin(a), r + r * std::cos(a)};
}

}  // namespace

Eigen::Vector3d SimulatedSequence::position(double u) const {
  const double z = options_.altitude_m + 0.3 * std::sin(0.7 * u);
  if (options_.path == SequencePath::straight)
    return {kStraightStartX + kStraightMPerRad * u, 0.5 * std::sin(0.8 * u), z};
  if (options_.path == SequencePath::out_and_back) {
    const Eigen::Vector2d xy = out_and_back(u);
    return {xy.x(), xy.y(), z};
  }
  return {kA * std::sin(u), 0.5 * kB * std::sin(2 * u), z};
}

double SimulatedSequence::path_parameter(double t) const {
  const double s = t - options_.rest_s;
  if (s <= 0) return 0;
  const double w = angular_rate_;
  if (s < kRamp_s)
    return w * (s / 2 - kRamp_s / (2 * std::numbers::pi) * std::sin(std::numbers::pi * s / kRamp_s));
  return w * (kRamp_s / 2 + (s - kRamp_s));
}

Eigen::Isometry3d SimulatedSequence::T_WS(double t) const {
  const double u = path_parameter(t);
  const Eigen::Vector3d d = (position(u + 1e-4) - position(u - 1e-4)) / 2e-4;  // heading along the path
  const double yaw = std::atan2(d.y(), d.x());
  const double roll = 0.05 * std::sin(1.3 * u), pitch = 0.05 * std::sin(0.9 * u);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() =
      (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  T.translation() = position(u);
  return T;
}

double SimulatedSequence::distance_m(double t0, double t1) const {
  double d = 0;
  const double step = 0.01;
  for (double t = t0; t + step <= t1; t += step)
    d += (T_WS(t + step).translation() - T_WS(t).translation()).norm();
  return d;
}

SequenceOptions mission_camera_options(double duration_s, std::uint64_t forest_seed) {
  SequenceOptions options;
  options.duration_s = duration_s;
  options.width = 320;
  options.height = 240;
  options.focal_px = 190;
  options.seed = forest_seed;
  return options;
}

SimulatedSequence::SimulatedSequence(const SequenceOptions& options) : options_(options) {
  // Speed along the path at u: |dp/du| ω; the mean of |dp/du| over a lap sets ω.
  double mean_speed_per_rad = 0;
  for (int k = 0; k < 1000; ++k) {
    const double u = 2 * std::numbers::pi * k / 1000;
    mean_speed_per_rad += (position(u + 1e-4) - position(u - 1e-4)).norm() / 2e-4 / 1000;
  }
  angular_rate_ = options.speed_mps / mean_speed_per_rad;

  rig_.camera.width = options.width;
  rig_.camera.height = options.height;
  rig_.camera.fx = rig_.camera.fy = options.focal_px;
  rig_.camera.cx = (options.width - 1) / 2.0;
  rig_.camera.cy = (options.height - 1) / 2.0;

  // The path as flown (a figure-eight repeats its first lap), sampled every ~5 cm.
  const bool laps = options.path != SequencePath::straight;
  const double u_end = laps ? 2 * std::numbers::pi : path_parameter(options.duration_s) + 1;
  const int samples = static_cast<int>(std::ceil(u_end / (2 * std::numbers::pi) * 2000));
  std::vector<Eigen::Vector3d> path;
  for (int k = 0; k < samples; ++k) path.push_back(position(u_end * k / samples));
  sim::ForestOptions fo;
  fo.size_m = 80;
  for (const auto& p : path) fo.size_m = std::max(fo.size_m, 2 * (std::abs(p.x()) + 20));
  fo.trees_per_hectare = options.trees_per_hectare;
  fo.seed = options.seed;
  sim::Forest forest = sim::generate_forest(fo);
  std::erase_if(forest.trees, [&](const sim::Tree& tree) {
    return std::any_of(path.begin(), path.end(), [&](const Eigen::Vector3d& p) {
      return std::hypot(p.x() - tree.x, p.y() - tree.y) < 1.5 + tree.radius;
    });
  });
  world_ = std::make_shared<sim::World>(std::move(forest));

  sim::ImuModel model(sim::ImuNoise{}, options.imu_rate_hz, options.seed);
  const double imu_dt = 1.0 / options.imu_rate_hz, h = 1e-3;
  const Eigen::Vector3d gravity(0, 0, -9.81);
  for (double t = 0; t <= options.duration_s; t += imu_dt) {
    const Eigen::Isometry3d T = T_WS(t);
    const Eigen::Vector3d rate = log_so3(T_WS(t - h).linear().transpose() * T_WS(t + h).linear()) / (2 * h);
    const Eigen::Vector3d accel =
        (T_WS(t + h).translation() - 2 * T.translation() + T_WS(t - h).translation()) / (h * h);
    const sim::ImuSample s = model.measure(rate, T.linear().transpose() * (accel - gravity));
    imu_.push_back(
        {static_cast<std::int64_t>(std::llround(t * 1e9)), s.angular_velocity, s.linear_acceleration});
  }
  for (double t = options.rest_s * 0.9; t <= options.duration_s - 0.1; t += 1.0 / options.camera_rate_hz) {
    frame_stamps_.push_back(static_cast<std::int64_t>(std::llround(t * 1e9)));
  }
}

sim::StereoImages SimulatedSequence::render(std::size_t frame) const {
  sim::RenderOptions ro;
  ro.pixel_noise_stddev = 2.0;
  ro.texture_seed = options_.seed;  // as sim.forest: another forest has another ground
  return sim::render_stereo(*world_, rig_, T_WS(frame_stamps_[frame] * 1e-9), ro, frame + 1);
}

StereoCamera SimulatedSequence::camera() const {
  const auto& c = rig_.camera;
  return {c.fx, c.fy, c.cx, c.cy, rig_.baseline_m, c.width, c.height};
}

ImuNoiseParameters SimulatedSequence::imu_noise() const {
  const sim::ImuNoise n;
  return {n.gyro_noise_density, n.gyro_random_walk, n.accel_noise_density, n.accel_random_walk};
}

}  // namespace canopy::estimator::vio::test
