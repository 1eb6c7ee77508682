#include "canopy/mpc/linear_mpc.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <functional>
#include <optional>

#include "canopy/mpc/geometric_controller.hpp"
#include "canopy/mpc/reference_trajectory.hpp"
#include "canopy/sim/quadrotor.hpp"

namespace canopy::mpc {
namespace {

TEST(LinearMpcOptions, DefaultsAreValid) {
  std::string error;
  EXPECT_TRUE(LinearMpcOptions{}.IsValid(&error)) << error;
  EXPECT_TRUE(GeometricControllerOptions{}.IsValid(&error)) << error;
  LinearMpcOptions bad;
  bad.weight_thrust = 0;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_EQ(error, "LinearMpcOptions: weight.thrust must be > 0 (the QP must be convex), got 0");
}

// The exact discretisation equals a fine numerical integration of the same model.
TEST(Discretize, MatchesNumericalIntegration) {
  Eigen::MatrixXd A(3, 3), B(3, 1);
  A << 0, 1, 0, 0, -0.17, 9.81, 0, 0, -1 / 0.16;
  B << 0, 0, 1 / 0.16;
  const auto model = discretize_zoh(A, B, 0.05);
  Eigen::Vector3d x(0.3, -0.5, 0.1);
  const double u = 0.2;
  Eigen::Vector3d integrated = x;
  const int steps = 50000;
  const double h = 0.05 / steps;
  for (int i = 0; i < steps; ++i) {  // RK4
    auto f = [&](const Eigen::Vector3d& s) -> Eigen::Vector3d { return A * s + B * u; };
    const Eigen::Vector3d k1 = f(integrated), k2 = f(integrated + h / 2 * k1),
                          k3 = f(integrated + h / 2 * k2), k4 = f(integrated + h * k3);
    integrated += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  EXPECT_LT((model.A * x + model.B * u - integrated).norm(), 1e-10);
}

std::vector<ReferencePoint> constant(const ReferencePoint& p, int n) {
  return std::vector<ReferencePoint>(n + 1, p);
}

// At the reference and at rest the MPC holds hover: level, thrust = m·g.
TEST(LinearMpc, HoverWithZeroErrorStaysPut) {
  LinearMpc mpc(LinearMpcOptions{});
  VehicleState state;
  state.position = Eigen::Vector3d(1, 2, 3);
  ReferencePoint hover;
  hover.position = state.position;
  MpcReport report;
  const auto command = mpc.solve(state, constant(hover, 20), &report);
  EXPECT_TRUE(report.converged);
  EXPECT_NEAR(command.roll, 0, 1e-9);
  EXPECT_NEAR(command.pitch, 0, 1e-9);
  EXPECT_NEAR(command.thrust_n, 1.5 * 9.81, 1e-6);
}

// A far reference saturates the tilt at its limit and the thrust within its bounds.
TEST(LinearMpc, ConstraintsHoldUnderSaturation) {
  LinearMpcOptions options;
  LinearMpc mpc(options);
  VehicleState state;
  for (const Eigen::Vector3d& target :
       {Eigen::Vector3d(50, 0, 0), Eigen::Vector3d(0, -50, 0), Eigen::Vector3d(0, 0, 40),
        Eigen::Vector3d(0, 0, -40), Eigen::Vector3d(30, 30, 10)}) {
    ReferencePoint far;
    far.position = target;
    mpc.reset();
    const auto command = mpc.solve(state, constant(far, options.horizon));
    const double tilt = options.max_tilt_deg * M_PI / 180;
    EXPECT_LE(std::abs(command.pitch), tilt + 1e-12);
    EXPECT_LE(std::abs(command.roll), tilt + 1e-12);
    EXPECT_GE(command.thrust_n, options.min_thrust_n - 1e-9);
    EXPECT_LE(command.thrust_n, options.max_thrust_n + 1e-9);
    if (target.x() > 40) {
      EXPECT_NEAR(command.pitch, tilt, 1e-9);  // full tilt forward (+x: positive pitch)
    }
    if (target.y() < -40) {
      EXPECT_NEAR(command.roll, tilt, 1e-9);  // -y needs positive roll
    }
  }
}

// Closed loop on the simulator's vehicle model: a 3 m step settles without overshooting much.
double closed_loop_step(bool use_mpc) {
  sim::QuadrotorState start;
  start.position = Eigen::Vector3d(0, 0, 1.5);
  start.thrust_n = 1.5 * 9.81;
  sim::Quadrotor drone(sim::QuadrotorParams{}, start);
  LinearMpc mpc(LinearMpcOptions{});
  ReferencePoint goal;
  goal.position = Eigen::Vector3d(3, -2, 2.5);
  const auto reference = ReferenceTrajectory::hold(goal);
  sim::AttitudeThrustCommand command{Eigen::Quaterniond::Identity(), drone.hover_thrust_n()};
  double max_beyond = 0;
  for (int ms = 0; ms < 8000; ++ms) {
    if (ms % 20 == 0) {  // 50 Hz controller
      const VehicleState s{drone.state().position, drone.state().velocity, drone.state().attitude};
      const AttitudeCommand c = use_mpc ? mpc.solve(s, reference.window(ms * 1'000'000LL, 20, 0.05))
                                        : geometric_control(GeometricControllerOptions{}, s, goal);
      command = {c.attitude(), c.thrust_n};
    }
    drone.step(command, 1e-3);
    max_beyond = std::max(max_beyond, drone.state().position.x() - goal.position.x());
  }
  EXPECT_LT((drone.state().position - goal.position).norm(), 0.02);
  EXPECT_LT(drone.state().velocity.norm(), 0.02);
  return max_beyond;
}

TEST(ClosedLoop, MpcSettlesOnAStep) { EXPECT_LT(closed_loop_step(true), 0.3); }
TEST(ClosedLoop, GeometricSettlesOnAStep) { EXPECT_LT(closed_loop_step(false), 0.5); }

// The simulator's vehicle at 1.5 m, flown by the MPC at 50 Hz on the reference
// `window(ms)` gives, each command reaching the vehicle `command_latency_ms` after the
// state it was computed from (the graph's odometry-to-command delay).
struct FlightSetup {
  double max_speed = 0;  // the MPC's speed limit (0: none)
  Eigen::Vector3d start_velocity = Eigen::Vector3d::Zero();
  double start_pitch_rad = 0;
  int duration_ms = 0;
  int command_latency_ms = 0;
};
struct Flight {
  double peak_speed = 0;
  Eigen::Vector3d final_position = Eigen::Vector3d::Zero();
};
Flight fly_mpc(const FlightSetup& setup, const std::function<std::vector<ReferencePoint>(int ms)>& window,
               const std::function<void(const sim::QuadrotorState&)>& each_ms = {}) {
  sim::QuadrotorState start;
  start.position = Eigen::Vector3d(0, 0, 1.5);
  start.velocity = setup.start_velocity;
  start.attitude = Eigen::AngleAxisd(setup.start_pitch_rad, Eigen::Vector3d::UnitY());
  start.thrust_n = 1.5 * 9.81 / std::cos(setup.start_pitch_rad);
  sim::Quadrotor drone(sim::QuadrotorParams{}, start);
  LinearMpcOptions options;
  options.max_speed_mps = setup.max_speed;
  LinearMpc mpc(options);
  sim::AttitudeThrustCommand command{start.attitude, start.thrust_n};
  std::deque<std::pair<int, sim::AttitudeThrustCommand>> in_flight;  // (applied at ms, command)
  Flight flight;
  for (int ms = 0; ms < setup.duration_ms; ++ms) {
    if (ms % 20 == 0) {
      const VehicleState s{drone.state().position, drone.state().velocity, drone.state().attitude};
      const AttitudeCommand c = mpc.solve(s, window(ms));
      in_flight.push_back({ms + setup.command_latency_ms, {c.attitude(), c.thrust_n}});
    }
    while (!in_flight.empty() && in_flight.front().first <= ms) {
      command = in_flight.front().second;
      in_flight.pop_front();
    }
    drone.step(command, 1e-3);
    flight.peak_speed = std::max(flight.peak_speed, drone.state().velocity.norm());
    if (each_ms) each_ms(drone.state());
  }
  flight.final_position = drone.state().position;
  return flight;
}

// The vehicle at rest, 2 m behind a reference that cruises at 3 m/s along x (a lag, a
// correction or a new plan that starts ahead): the fastest it flies while catching up.
double peak_speed_catching_up(double max_speed) {
  std::vector<TrajectorySample> samples;
  for (int i = 0; i <= 400; ++i) {
    TrajectorySample s{0.05 * i, {}};
    s.point.position = Eigen::Vector3d(2 + 3.0 * s.t, 0.5, 1.5);
    s.point.velocity = Eigen::Vector3d(3.0, 0, 0);
    samples.push_back(s);
  }
  const ReferenceTrajectory reference(0, samples);
  return fly_mpc({.max_speed = max_speed, .duration_ms = 15000},
                 [&](int ms) { return reference.window(ms * 1'000'000LL, 20, 0.05); })
      .peak_speed;
}

TEST(ClosedLoop, TheSpeedLimitHoldsWhileCatchingUp) {
  EXPECT_GT(peak_speed_catching_up(0), 3.5) << "without a limit it races to catch up";
  EXPECT_LE(peak_speed_catching_up(3.0), 3.0 * 1.03);
}

// Positions out of reach at the limit are pursued from the vehicle at rest: the pursuit's
// velocity turns towards them by at most max_accel·Ts per step, within the limit, and its
// positions follow that velocity. Samples within reach are kept; velocities are capped.
TEST(SpeedGoverned, PursuesWhatCannotBeReachedAsTheVehicleCouldFlyIt) {
  std::vector<ReferencePoint> reference(4);
  for (int k = 0; k < 4; ++k) {
    reference[k].position = Eigen::Vector3d(3.0 + k, 0, 0);
    reference[k].velocity = Eigen::Vector3d(0, 4.0, 0);
  }
  // The vehicle is not behind the reference along its velocity (y): no delay.
  const auto governed =
      speed_governed(reference, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), {2.0, 2.0}, 0.5);
  EXPECT_EQ(governed[0].position, Eigen::Vector3d::Zero());  // nothing is reachable in no time
  EXPECT_EQ(governed[0].velocity, Eigen::Vector3d(0, 2.0, 0));
  const Eigen::Vector3d expected_speeds(1.0, 2.0, 2.0);  // 1 m/s more per step, up to the limit
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  for (int k = 1; k < 4; ++k) {
    position += Eigen::Vector3d(expected_speeds[k - 1], 0, 0) * 0.5;
    EXPECT_NEAR((governed[k].velocity - Eigen::Vector3d(expected_speeds[k - 1], 0, 0)).norm(), 0, 1e-12) << k;
    EXPECT_NEAR((governed[k].position - position).norm(), 0, 1e-12) << k;
  }
  const auto near =
      speed_governed(reference, Eigen::Vector3d(3.5, 0, 0), Eigen::Vector3d::Zero(), {2.0, 2.0}, 0.5);
  for (int k = 1; k < 4; ++k) {
    EXPECT_EQ(near[k].position, reference[k].position) << k;  // within reach: kept
    EXPECT_EQ(near[k].velocity, Eigen::Vector3d(0, 2.0, 0)) << k;
  }
}

// A reference cruising at 3 m/s along x jumps after 3 s (an estimator correction the
// reference was not moved with, as with anchor.none): the fastest the vehicle, flying
// with it until then, flies while it closes the gap.
double peak_speed_after_a_jump(const Eigen::Vector3d& jump) {
  constexpr double kCruise = 3.0, kJumpS = 3.0;
  auto reference_at = [&](double t) {
    TrajectorySample s{t, {}};
    s.point.position = Eigen::Vector3d(kCruise * t, 0, 1.5) + (t >= kJumpS ? jump : Eigen::Vector3d::Zero());
    s.point.velocity = Eigen::Vector3d(kCruise, 0, 0);
    return s;
  };
  const Flight flight =
      fly_mpc({.max_speed = kCruise, .start_velocity = {kCruise, 0, 0}, .duration_ms = 8000}, [&](int ms) {
        std::vector<ReferencePoint> window;
        for (int k = 0; k <= LinearMpcOptions{}.horizon; ++k)
          window.push_back(reference_at(ms * 1e-3 + 0.05 * k).point);
        return window;
      });
  EXPECT_LT(std::abs(flight.final_position.y() - jump.y()), 0.1) << "the sideways gap is closed";
  return flight.peak_speed;
}

TEST(ClosedLoop, TheSpeedLimitHoldsAfterTheReferenceJumps) {
  for (const Eigen::Vector3d& jump : {Eigen::Vector3d(0.8, -1.2, 0), Eigen::Vector3d(-1.5, 0.5, 0),
                                      Eigen::Vector3d(-2.5, -1, 0.5), Eigen::Vector3d(2.5, 1, 0)})
    EXPECT_LE(peak_speed_after_a_jump(jump), 3.0 * 1.03) << jump.transpose();
}

// A vehicle 0.9 m behind a reference cruising at 3 m/s along x: the reference is
// delayed by the 0.3 s lag (no catching up along the path). 0.2 m beside it as well:
// that offset is closed, never faster than the limit, the velocity turning within it.
TEST(SpeedGoverned, DelaysTheReferenceByTheLagAlongItsPath) {
  std::vector<ReferencePoint> reference(21);
  for (int k = 0; k <= 20; ++k) {
    reference[k].position = Eigen::Vector3d(0.15 * k, 0, 1);
    reference[k].velocity = Eigen::Vector3d(3, 0, 0);
  }
  const auto behind =
      speed_governed(reference, Eigen::Vector3d(-0.9, 0, 1), Eigen::Vector3d(3, 0, 0), {3.0, 3.0}, 0.05);
  for (int k = 0; k <= 20; ++k) {
    EXPECT_NEAR((behind[k].position - Eigen::Vector3d(-0.9 + 0.15 * k, 0, 1)).norm(), 0, 1e-9) << k;
    EXPECT_EQ(behind[k].velocity, Eigen::Vector3d(3, 0, 0));
  }
  const Eigen::Vector3d beside(-0.9, 0.2, 1);
  const auto governed = speed_governed(reference, beside, Eigen::Vector3d(3, 0, 0), {3.0, 3.0}, 0.05);
  for (int k = 1; k <= 20; ++k) {
    EXPECT_LE((governed[k].position - governed[k - 1].position).norm(), 3.0 * 0.05 + 1e-12) << k;
    EXPECT_LE(governed[k].velocity.norm(), 3.0 + 1e-12) << k;
    if (k > 1) {
      EXPECT_LE((governed[k].velocity - governed[k - 1].velocity).norm(), 3.0 * 0.05 + 1e-12) << k;
    }
  }
  EXPECT_LT(governed[1].position.y(), 0.2);
  EXPECT_LT(std::abs(governed[20].position.y()), 0.05);
}

// The reference accelerates to 3 m/s, cruises 20 s and brakes to rest, the vehicle
// starting with it: the speed limit holds throughout (a vehicle that had fallen behind
// during the cruise overshot it while catching up as the reference braked), and it
// stops where the reference does.
TEST(ClosedLoop, TheSpeedLimitHoldsWhenTheReferenceBrakesAfterALongCruise) {
  constexpr double kAccel = 2.0, kCruise = 3.0, kCruiseS = 20.0;
  const double ramp_s = kCruise / kAccel, ramp_m = 0.5 * kCruise * ramp_s;
  std::vector<TrajectorySample> samples;
  for (double t = 0; t <= 2 * ramp_s + kCruiseS + 1e-9; t += 0.05) {
    TrajectorySample s{t, {}};
    double x = 0, v = 0, a = 0;
    if (t < ramp_s) {
      a = kAccel;
      v = kAccel * t;
      x = 0.5 * kAccel * t * t;
    } else if (t < ramp_s + kCruiseS) {
      v = kCruise;
      x = ramp_m + kCruise * (t - ramp_s);
    } else {
      const double b = t - ramp_s - kCruiseS;  // braking for b seconds
      a = -kAccel;
      v = kCruise - kAccel * b;
      x = ramp_m + kCruise * kCruiseS + kCruise * b - 0.5 * kAccel * b * b;
    }
    s.point.position = Eigen::Vector3d(x, 0, 1.5);
    s.point.velocity = Eigen::Vector3d(std::max(v, 0.0), 0, 0);
    s.point.acceleration = Eigen::Vector3d(a, 0, 0);
    samples.push_back(s);
  }
  const ReferenceTrajectory reference(0, samples);
  const int end_ms = static_cast<int>(1000 * (2 * ramp_s + kCruiseS + 3));
  const Flight flight = fly_mpc({.max_speed = kCruise, .duration_ms = end_ms},
                                [&](int ms) { return reference.window(ms * 1'000'000LL, 20, 0.05); });
  EXPECT_LE(flight.peak_speed, kCruise * 1.03);
  EXPECT_GT(flight.peak_speed, kCruise * 0.97);
  EXPECT_LT((flight.final_position - samples.back().point.position).norm(), 0.1);
}

// The reference accelerates at 2.5 m/s² to 2 m/s and cruises, the vehicle starting
// with it at rest: the lag that its response builds up while accelerating is taken back
// during the cruise, below the limit (a delay held for good kept it for the rest of the
// flight).
TEST(ClosedLoop, TheLagOfAnAccelerationIsTakenBackBelowTheLimit) {
  constexpr double kAccel = 2.5, kCruise = 2.0, kEndS = 8.0;
  const double ramp_s = kCruise / kAccel;
  auto x_at = [&](double t) {
    return t < ramp_s ? 0.5 * kAccel * t * t : 0.5 * kCruise * ramp_s + kCruise * (t - ramp_s);
  };
  std::vector<TrajectorySample> samples;
  for (double t = 0; t <= kEndS + 2 + 1e-9; t += 0.05) {
    TrajectorySample s{t, {}};
    s.point.position = Eigen::Vector3d(x_at(t), 0, 1.5);
    s.point.velocity = Eigen::Vector3d(std::min(kAccel * t, kCruise), 0, 0);
    s.point.acceleration = Eigen::Vector3d(t < ramp_s ? kAccel : 0, 0, 0);
    samples.push_back(s);
  }
  const ReferenceTrajectory reference(0, samples);
  const Flight flight = fly_mpc({.max_speed = 3.0, .duration_ms = static_cast<int>(kEndS * 1000)},
                                [&](int ms) { return reference.window(ms * 1'000'000LL, 20, 0.05); });
  EXPECT_LT(std::abs(flight.final_position.x() - x_at(kEndS)), 0.03);
  EXPECT_LE(flight.peak_speed, 3.0 * 1.03);
}

// A vehicle 1.5 m behind its reference (a correction the reference was not moved with,
// as with anchor.none) while the reference slows to 1 m/s for a corner and accelerates
// back to the limit: the lag is taken back only by what the fastest part of the horizon
// leaves below the limit, so the speed limit holds (taken back by what the reference's
// present speed leaves, the vehicle reached 3.15 m/s in Table I's anchor.none, seed 7).
TEST(ClosedLoop, TheSpeedLimitHoldsWhileALagIsTakenBackAndTheReferenceAccelerates) {
  constexpr double kCruise = 3.0, kSlow = 1.0, kAccel = 2.5, kLagM = 1.5;
  const double ramp_s = (kCruise - kSlow) / kAccel;
  std::vector<TrajectorySample> samples;
  double x = kLagM, v = kCruise;
  for (double t = 0; t <= 12 + 1e-9; t += 0.01) {
    const double a = t < 2 ? 0 : t < 2 + ramp_s ? -kAccel : t < 2 + 2 * ramp_s ? kAccel : 0;
    if (static_cast<int>(std::lround(t * 100)) % 5 == 0) {
      TrajectorySample s{t, {}};
      s.point.position = Eigen::Vector3d(x, 0, 1.5);
      s.point.velocity = Eigen::Vector3d(v, 0, 0);
      s.point.acceleration = Eigen::Vector3d(a, 0, 0);
      samples.push_back(s);
    }
    x += v * 0.01 + 0.5 * a * 1e-4;
    v += a * 0.01;
  }
  const ReferenceTrajectory reference(0, samples);
  const Flight flight =
      fly_mpc({.max_speed = kCruise, .start_velocity = {kCruise, 0, 0}, .duration_ms = 12000},
              [&](int ms) { return reference.window(ms * 1'000'000LL, 20, 0.05); });
  EXPECT_LE(flight.peak_speed, kCruise * 1.03);
}

// The vehicle accelerates along x at 2.5 m/s² (pitched about 14°) towards 3 m/s; after
// 0.6 s the reference climbs 1 m at once (a correction that moved the estimate down). The
// climb's extra thrust must not push the vehicle forward: its forward speed stays what
// it is in the same flight without the climb.
TEST(ClosedLoop, AClimbWhileTiltedAddsNoForwardAcceleration) {
  auto forward_speeds = [](double climb_m) {
    constexpr double kAccel = 2.5, kCruise = 3.0, kClimbS = 0.6;
    std::vector<TrajectorySample> samples;
    for (double t = 0; t <= 6; t += 0.05) {
      TrajectorySample s{t, {}};
      const double ramp_s = kCruise / kAccel, v = std::min(kAccel * t, kCruise);
      const double x = t < ramp_s ? 0.5 * kAccel * t * t : 0.5 * kCruise * ramp_s + kCruise * (t - ramp_s);
      s.point.position = Eigen::Vector3d(x, 0, 1.5 + (t >= kClimbS ? climb_m : 0.0));
      s.point.velocity = Eigen::Vector3d(v, 0, 0);
      s.point.acceleration = Eigen::Vector3d(t < ramp_s ? kAccel : 0.0, 0, 0);
      samples.push_back(s);
    }
    const ReferenceTrajectory reference(0, samples);
    std::vector<double> speeds;
    fly_mpc(
        {.duration_ms = 3000}, [&](int ms) { return reference.window(ms * 1'000'000LL, 20, 0.05); },
        [&](const sim::QuadrotorState& state) { speeds.push_back(state.velocity.x()); });
    return speeds;
  };
  const std::vector<double> level = forward_speeds(0), climbing = forward_speeds(1.0);
  double largest_difference = 0;
  for (std::size_t i = 0; i < level.size(); ++i)
    largest_difference = std::max(largest_difference, std::abs(climbing[i] - level[i]));
  EXPECT_LT(largest_difference, 0.05);  // 0.17 m/s with the small-angle model
}

// Anchor-none seed 4 of the Table I experiment, replayed: the vehicle accelerates at
// 2 m/s² from 2.2 to 3 m/s when a loop closure moves its estimate (the reference jumps by
// the correction), and 0.12 s later a new plan starts at the vehicle at 3 m/s, climbing.
// Commands reach the vehicle 20–40 ms after their state, as in the graph. The speed
// limit holds (pursuing the jumped reference at the limit without turning the velocity
// gradually reached 3.12–3.35 m/s here).
TEST(ClosedLoop, TheSpeedLimitHoldsAfterACorrectionWhileAccelerating) {
  constexpr double kStart = 2.2, kAccel = 2.0, kCruise = 3.0, kReplanAfterS = 0.12;
  const double ramp_s = (kCruise - kStart) / kAccel;
  const Eigen::Vector3d replan_velocity = Eigen::Vector3d(2.96, 0.14, 0.49).normalized() * kCruise;
  for (int latency_ms : {20, 40}) {
    for (double jump_s : {0.2, 0.3, 0.4}) {
      for (const Eigen::Vector3d& jump :
           {Eigen::Vector3d(0.42, 0.94, 0.44), Eigen::Vector3d(0.42, -0.94, -0.44)}) {
        auto ramp_at = [&](double t) {
          ReferencePoint p;
          const double x = t < ramp_s
                               ? kStart * t + 0.5 * kAccel * t * t
                               : kStart * ramp_s + 0.5 * kAccel * ramp_s * ramp_s + kCruise * (t - ramp_s);
          p.position = Eigen::Vector3d(x, 0, 1.5) + (t >= jump_s ? jump : Eigen::Vector3d::Zero());
          p.velocity = Eigen::Vector3d(t < ramp_s ? kStart + kAccel * t : kCruise, 0, 0);
          p.acceleration = Eigen::Vector3d(t < ramp_s ? kAccel : 0.0, 0, 0);
          return p;
        };
        std::optional<Eigen::Vector3d> replanned_at;
        Eigen::Vector3d position = Eigen::Vector3d::Zero();
        const FlightSetup setup{.max_speed = kCruise,
                                .start_velocity = {kStart, 0, 0},
                                .start_pitch_rad = 0.25,
                                .duration_ms = 3000,
                                .command_latency_ms = latency_ms};
        const Flight flight = fly_mpc(
            setup,
            [&](int ms) {
              const double now = ms * 1e-3;
              if (!replanned_at && now >= jump_s + kReplanAfterS) replanned_at = position;
              std::vector<ReferencePoint> window;
              for (int k = 0; k <= LinearMpcOptions{}.horizon; ++k) {
                const double t = now + 0.05 * k;
                if (!replanned_at) {
                  window.push_back(ramp_at(t));
                  continue;
                }
                ReferencePoint p;
                p.position = *replanned_at + replan_velocity * (t - jump_s - kReplanAfterS);
                p.velocity = replan_velocity;
                window.push_back(p);
              }
              return window;
            },
            [&](const sim::QuadrotorState& state) { position = state.position; });
        EXPECT_LE(flight.peak_speed, kCruise * 1.03)
            << "latency " << latency_ms << " ms, jump " << jump.transpose() << " at " << jump_s << " s";
      }
    }
  }
}

TEST(ReferenceTrajectory, InterpolatesAndHoldsTheEnd) {
  ReferencePoint a, b;
  b.position = Eigen::Vector3d(2, 0, 0);
  a.velocity = b.velocity = Eigen::Vector3d(1, 0, 0);
  b.yaw = 0.2;
  const ReferenceTrajectory trajectory(1'000'000'000, {{0.0, a}, {2.0, b}});
  EXPECT_NEAR(trajectory.at(2'000'000'000).position.x(), 1.0, 1e-12);
  EXPECT_NEAR(trajectory.at(2'000'000'000).yaw, 0.1, 1e-12);
  EXPECT_EQ(trajectory.at(0).position, a.position);
  const auto end = trajectory.at(9'000'000'000);
  EXPECT_EQ(end.position, b.position);
  EXPECT_EQ(end.velocity, Eigen::Vector3d::Zero());  // hover at the end
  EXPECT_EQ(trajectory.window(1'000'000'000, 20, 0.05).size(), 21u);
  EXPECT_THROW(ReferenceTrajectory(0, {{1.0, a}, {1.0, b}}), std::invalid_argument);
}

}  // namespace
}  // namespace canopy::mpc
