#include "canopy/sim/simulator.hpp"

#include <gtest/gtest.h>

namespace canopy::sim {
namespace {

SimulatorOptions empty_world(double command_timeout_s) {
  SimulatorOptions o;
  o.forest.trees_per_hectare = 0;
  o.command_timeout_s = command_timeout_s;
  return o;
}

// One tilted command, then none: the vehicle would accelerate forever on the last
// command; with the failsafe it brakes to a hover 0.5 s after the commands stop.
double speed_after_commands_stop(double command_timeout_s, bool* failsafe_began) {
  Simulator sim(empty_world(command_timeout_s));
  const Eigen::Quaterniond pitched(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()));
  sim.set_command({pitched, sim.vehicle().hover_thrust_n() / std::cos(0.2)});
  *failsafe_began = false;
  for (std::int64_t t = 10'000'000; t <= 6'000'000'000; t += 10'000'000) {
    *failsafe_began |= sim.advance_to(t).failsafe_began;
  }
  return sim.vehicle().state().velocity.norm();
}

TEST(Simulator, BrakesToAHoverWhenTheCommandsStop) {
  bool failsafe = false;
  EXPECT_LT(speed_after_commands_stop(0.5, &failsafe), 0.1);
  EXPECT_TRUE(failsafe);
  EXPECT_GT(speed_after_commands_stop(0.0, &failsafe), 5.0);  // timeout 0: the last command forever
  EXPECT_FALSE(failsafe);
}

TEST(Simulator, HoversUntilTheFirstCommandWithoutTheFailsafe) {
  Simulator sim(empty_world(0.5));
  for (std::int64_t t = 10'000'000; t <= 2'000'000'000; t += 10'000'000)
    EXPECT_FALSE(sim.advance_to(t).failsafe_began);
  EXPECT_FALSE(sim.in_failsafe());
  EXPECT_LT(sim.vehicle().state().velocity.norm(), 0.01);
}

TEST(Simulator, ANewCommandEndsTheFailsafe) {
  Simulator sim(empty_world(0.5));
  sim.set_command({Eigen::Quaterniond::Identity(), sim.vehicle().hover_thrust_n()});
  sim.advance_to(1'000'000'000);
  EXPECT_TRUE(sim.in_failsafe());
  sim.set_command({Eigen::Quaterniond::Identity(), sim.vehicle().hover_thrust_n()});
  EXPECT_FALSE(sim.in_failsafe());
}

}  // namespace
}  // namespace canopy::sim
