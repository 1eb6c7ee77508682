// Closed-loop tracking on the simulator's vehicle model with ground-truth state, for
// mpc.linear and control.geometric side by side: a lemniscate with 3 m/s peak speed
// (two laps, started on the reference) followed by a 10 m step. Controllers at 50 Hz,
// physics at 1 kHz. JSON lines: rmse_m, max_err_m (lemniscate), step settle time,
// solve time p50/p99 per control step.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "bench_statistics.hpp"
#include "canopy/mpc/geometric_controller.hpp"
#include "canopy/mpc/linear_mpc.hpp"
#include "canopy/mpc/reference_trajectory.hpp"
#include "canopy/sim/quadrotor.hpp"

namespace {

using canopy::bench::percentile;

using canopy::mpc::ReferencePoint;

// x = A sin(ωt), y = A/2 sin(2ωt) at 1.5 m: peak speed √2·A·ω (at t = 0) = 3 m/s.
ReferencePoint lemniscate(double t) {
  const double A = 6.0, w = 3.0 / (std::sqrt(2.0) * A);
  ReferencePoint p;
  p.position = Eigen::Vector3d(A * std::sin(w * t), A / 2 * std::sin(2 * w * t), 1.5);
  p.velocity = Eigen::Vector3d(A * w * std::cos(w * t), A * w * std::cos(2 * w * t), 0);
  p.acceleration = Eigen::Vector3d(-A * w * w * std::sin(w * t), -2 * A * w * w * std::sin(2 * w * t), 0);
  p.yaw = std::atan2(p.velocity.y(), p.velocity.x());
  return p;
}

void run(bool use_mpc) {
  const double lap = 2 * M_PI / (3.0 / (std::sqrt(2.0) * 6.0));
  const ReferencePoint first = lemniscate(0);
  canopy::sim::QuadrotorState start;
  start.position = first.position;
  start.velocity = first.velocity;
  start.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(first.yaw, Eigen::Vector3d::UnitZ()));
  start.thrust_n = 1.5 * 9.81;
  canopy::sim::Quadrotor drone(canopy::sim::QuadrotorParams{}, start);
  canopy::mpc::LinearMpc mpc(canopy::mpc::LinearMpcOptions{});
  const canopy::mpc::GeometricControllerOptions geometric;
  canopy::sim::AttitudeThrustCommand command{start.attitude, drone.hover_thrust_n()};
  std::vector<double> solve_ms, errors;
  const int lemniscate_ms = static_cast<int>(2 * lap * 1000), total_ms = lemniscate_ms + 8000;
  ReferencePoint step_goal = lemniscate(2 * lap);
  step_goal.position.x() += 10.0;
  step_goal.velocity.setZero();
  step_goal.acceleration.setZero();
  double settle_s = -1;
  for (int ms = 0; ms < total_ms; ++ms) {
    const double t = ms * 1e-3;
    const bool stepping = ms >= lemniscate_ms;
    if (ms % 20 == 0) {
      const canopy::mpc::VehicleState s{drone.state().position, drone.state().velocity,
                                        drone.state().attitude};
      std::vector<ReferencePoint> window;
      for (int k = 0; k <= mpc.options().horizon; ++k) {
        window.push_back(stepping ? step_goal : lemniscate(t + k * 0.05));
      }
      const auto begin = std::chrono::steady_clock::now();
      const auto c = use_mpc ? mpc.solve(s, window) : canopy::mpc::geometric_control(geometric, s, window[0]);
      solve_ms.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - begin).count());
      command = {c.attitude(), c.thrust_n};
    }
    drone.step(command, 1e-3);
    if (!stepping && ms % 10 == 0)
      errors.push_back((drone.state().position - lemniscate(t + 1e-3).position).norm());
    if (stepping) {
      const double error = (drone.state().position - step_goal.position).norm();
      if (error > 0.1)
        settle_s = -1;
      else if (settle_s < 0)
        settle_s = t - lemniscate_ms * 1e-3;
    }
  }
  double sq = 0;
  for (const double e : errors) sq += e * e;
  std::printf(
      "{\"bench\":\"tracking\",\"controller\":\"%s\",\"rmse_m\":%.4f,\"max_err_m\":%.4f,\"step_10m_settle_"
      "s\":%.2f,"
      "\"solve_p50_ms\":%.4f,\"solve_p99_ms\":%.4f}\n",
      use_mpc ? "mpc.linear" : "control.geometric", std::sqrt(sq / static_cast<double>(errors.size())),
      *std::max_element(errors.begin(), errors.end()), settle_s, percentile(solve_ms, 0.5),
      percentile(solve_ms, 0.99));
}

}  // namespace

int main() {
  run(true);
  run(false);
  return 0;
}
