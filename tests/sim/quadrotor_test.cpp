#include "canopy/sim/quadrotor.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "canopy/sim/imu.hpp"

namespace canopy::sim {
namespace {

TEST(QuadrotorParams, DefaultsAreValid) {
  std::string error;
  EXPECT_TRUE(QuadrotorParams{}.IsValid(&error)) << error;
  QuadrotorParams weak;
  weak.max_thrust_n = 10;
  EXPECT_FALSE(weak.IsValid(&error));
  EXPECT_EQ(error,
            "QuadrotorParams: max_thrust_n must exceed the weight m·g (it could not hover), got 10 N for m·g "
            "= 14.715 N");
}

QuadrotorState hovering_at(double z, const Quadrotor* reference = nullptr) {
  QuadrotorState s;
  s.position = Eigen::Vector3d(0, 0, z);
  s.thrust_n = reference ? reference->hover_thrust_n() : 1.5 * 9.81;
  return s;
}

// Thrust = m·g with a level attitude holds altitude within 1 cm over 10 s (1 kHz).
TEST(Quadrotor, HoverEquilibrium) {
  Quadrotor drone(QuadrotorParams{}, hovering_at(2.0));
  const AttitudeThrustCommand hover{Eigen::Quaterniond::Identity(), drone.hover_thrust_n()};
  for (int i = 0; i < 10000; ++i) drone.step(hover, 1e-3);
  EXPECT_NEAR(drone.state().position.z(), 2.0, 0.01);
  EXPECT_LT(drone.state().position.head<2>().norm(), 1e-6);
}

// With no thrust and no drag the drone falls as z0 - g t²/2.
TEST(Quadrotor, FreeFall) {
  QuadrotorParams params;
  params.linear_drag_ns_per_m = 0;
  QuadrotorState start = hovering_at(100.0);
  start.thrust_n = 0;
  Quadrotor drone(params, start);
  for (int i = 0; i < 2000; ++i) drone.step({Eigen::Quaterniond::Identity(), 0.0}, 1e-3);
  EXPECT_NEAR(drone.state().position.z(), 100.0 - 0.5 * 9.81 * 4.0, 0.02);  // semi-implicit Euler: O(dt)
  EXPECT_NEAR(drone.state().velocity.z(), -9.81 * 2.0, 1e-9);
}

// A 20° roll step is reached within 0.5 s, with little overshoot.
TEST(Quadrotor, AttitudeStepResponse) {
  Quadrotor drone(QuadrotorParams{}, hovering_at(5.0));
  const double target = 20.0 * M_PI / 180.0;
  const AttitudeThrustCommand command{Eigen::Quaterniond(Eigen::AngleAxisd(target, Eigen::Vector3d::UnitX())),
                                      drone.hover_thrust_n()};
  double peak = 0, at_half_second = 0;
  for (int i = 1; i <= 1500; ++i) {
    drone.step(command, 1e-3);
    const double roll = Eigen::AngleAxisd(drone.state().attitude).angle();
    peak = std::max(peak, roll);
    if (i == 500) at_half_second = roll;
  }
  EXPECT_GT(at_half_second, 0.9 * target);
  EXPECT_LT(peak, 1.1 * target);
  EXPECT_NEAR(Eigen::AngleAxisd(drone.state().attitude).angle(), target, 0.01 * target);
}

TEST(ImuNoise, DefaultsAreValid) {
  std::string error;
  EXPECT_TRUE(ImuNoise{}.IsValid(&error)) << error;
}

// At rest the IMU reads +g along body z, with white noise of the configured density
// (±10 % over 60 s at 200 Hz; consecutive differences cancel the slow bias walk).
TEST(ImuModel, AtRestReadsGravityWithConfiguredNoise) {
  const ImuNoise noise;
  ImuModel imu(noise, 200.0, 3);
  const Eigen::Vector3d rate = Eigen::Vector3d::Zero(), force(0, 0, 9.81);
  const int n = 60 * 200;
  Eigen::Vector3d mean_force = Eigen::Vector3d::Zero();
  double gyro_diff_sq = 0, accel_diff_sq = 0;
  ImuSample previous = imu.measure(rate, force);
  for (int i = 1; i < n; ++i) {
    const ImuSample s = imu.measure(rate, force);
    mean_force += s.linear_acceleration / n;
    gyro_diff_sq += (s.angular_velocity - previous.angular_velocity).squaredNorm();
    accel_diff_sq += (s.linear_acceleration - previous.linear_acceleration).squaredNorm();
    previous = s;
  }
  EXPECT_NEAR(mean_force.z(), 9.81, 0.1);
  const double gyro_sigma = std::sqrt(gyro_diff_sq / (3.0 * (n - 1)) / 2.0);
  const double accel_sigma = std::sqrt(accel_diff_sq / (3.0 * (n - 1)) / 2.0);
  EXPECT_NEAR(gyro_sigma, noise.gyro_noise_density * std::sqrt(200.0),
              0.1 * noise.gyro_noise_density * std::sqrt(200.0));
  EXPECT_NEAR(accel_sigma, noise.accel_noise_density * std::sqrt(200.0),
              0.1 * noise.accel_noise_density * std::sqrt(200.0));
}

// Extra (unmodelled) noise adds in quadrature.
TEST(ImuModel, ExtraNoiseAddsInQuadrature) {
  ImuNoise noise;
  noise.gyro_random_walk = noise.accel_random_walk = 0;
  noise.extra_gyro_noise_density = 3 * noise.gyro_noise_density;
  ImuModel imu(noise, 200.0, 4);
  double sq = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) sq += imu.measure({0, 0, 0}, {0, 0, 0}).angular_velocity.squaredNorm();
  EXPECT_NEAR(std::sqrt(sq / (3.0 * n)), std::sqrt(10.0) * noise.gyro_noise_density * std::sqrt(200.0),
              0.05 * std::sqrt(10.0) * noise.gyro_noise_density * std::sqrt(200.0));
}

}  // namespace
}  // namespace canopy::sim
