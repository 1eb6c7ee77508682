#include "canopy/sim/failsafe.hpp"

#include <gtest/gtest.h>

namespace canopy::sim {
namespace {

// Flying at 4 m/s, climbing, pitched and yawed: the braking command stops the vehicle
// within a few seconds, near its height, keeping its heading.
TEST(BrakingCommand, StopsTheVehicleWhereItIsKeepingItsHeading) {
  const QuadrotorParams params;
  QuadrotorState start;
  start.position = Eigen::Vector3d(0, 0, 2);
  start.velocity = Eigen::Vector3d(3, -2.6, 0.5);
  start.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                                      Eigen::AngleAxisd(0.25, Eigen::Vector3d::UnitY()));
  Quadrotor drone(params, start);
  const double heading = heading_of(start.attitude);
  EXPECT_NEAR(heading, 0.7, 1e-12);
  for (int i = 0; i < 4000; ++i) drone.step(braking_command(drone.state(), params, heading), 0.001);
  EXPECT_LT(drone.state().velocity.norm(), 0.05);
  EXPECT_NEAR(drone.state().position.z(), 2.0, 0.5);
  EXPECT_LT((drone.state().position - start.position).head<2>().norm(), 4.0);
  EXPECT_NEAR(heading_of(drone.state().attitude), 0.7, 0.02);
}

TEST(BrakingCommand, DecelerationIsBounded) {
  QuadrotorState fast;
  fast.velocity = Eigen::Vector3d(20, 0, 0);
  const QuadrotorParams params;
  const AttitudeThrustCommand c = braking_command(fast, params, 0.0, 3.0);
  const Eigen::Vector3d thrust_axis = c.attitude * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(-thrust_axis.x() / thrust_axis.z(), 3.0 / params.gravity_mps2, 1e-9);  // tan(tilt) = a / g
  EXPECT_NEAR(c.thrust_n * thrust_axis.z(), params.mass_kg * params.gravity_mps2, 1e-9);
}

}  // namespace
}  // namespace canopy::sim
