// mpc.linear        — linear MPC (Tzoumanikas et al. 2019) tracking the reference.
// control.geometric — SE(3) geometric tracking controller (Lee et al. 2010), same ports.
//   inputs:  reference  (canopy_msgs/msg/ReferenceUpdate, optional): odometry and anchored trajectory
//   together
//            odometry   (nav_msgs/msg/Odometry, optional), trajectory (canopy_msgs/msg/Trajectory, optional):
//                       the same from two topics, when no anchoring runs
//   outputs: command    (canopy_msgs/msg/AttitudeThrust) at rate_hz
// Without odometry (or odometry older than stale_after_s) it commands hover at the
// last attitude's yaw and says so; without a trajectory it holds the first position
// it knew. Messages with non-finite values are rejected.
#include <chrono>
#include <cmath>
#include <optional>

#include "canopy/component.hpp"
#include "canopy/mpc/geometric_controller.hpp"
#include "canopy/mpc/linear_mpc.hpp"
#include "canopy/mpc/reference_trajectory.hpp"
#include "canopy/msgs/canopy_msgs/AttitudeThrust.hpp"
#include "canopy/msgs/canopy_msgs/ReferenceUpdate.hpp"
#include "canopy/msgs/eigen.hpp"
#include "canopy/msgs/nav_msgs/Odometry.hpp"
#include "canopy/msgs/stamp.hpp"

namespace canopy::mpc {

namespace {

std::optional<VehicleState> state_from(const nav_msgs::msg::Odometry& odometry) {
  VehicleState s;
  s.position = msgs::to_eigen(odometry.pose().pose().position());
  s.attitude = msgs::to_eigen(odometry.pose().pose().orientation());
  s.velocity = s.attitude.normalized() * msgs::to_eigen(odometry.twist().twist().linear());  // twist is in S
  if (!s.position.allFinite() || !s.velocity.allFinite() || !s.attitude.coeffs().allFinite() ||
      s.attitude.norm() < 1e-6) {
    return std::nullopt;
  }
  return s;
}

std::optional<ReferenceTrajectory> trajectory_from(const canopy_msgs::msg::Trajectory& trajectory) {
  std::vector<TrajectorySample> samples;
  for (const auto& s : trajectory.states()) {
    TrajectorySample sample{s.t(), {}};
    sample.point.position = msgs::to_eigen(s.position());
    sample.point.velocity = msgs::to_eigen(s.velocity());
    sample.point.acceleration = msgs::to_eigen(s.acceleration());
    sample.point.yaw = euler_zyx(msgs::to_eigen(s.orientation()).normalized().toRotationMatrix()).yaw;
    if (!std::isfinite(s.t()) || !sample.point.position.allFinite() || !sample.point.velocity.allFinite() ||
        !sample.point.acceleration.allFinite() || !std::isfinite(sample.point.yaw)) {
      return std::nullopt;
    }
    if (!samples.empty() && !(sample.t > samples.back().t)) return std::nullopt;
    samples.push_back(sample);
  }
  if (samples.empty()) return std::nullopt;
  return ReferenceTrajectory(msgs::from_msg(trajectory.header().stamp()).ns, std::move(samples));
}

}  // namespace

class ControllerComponent : public Component {
 public:
  explicit ControllerComponent(bool mpc) : use_mpc_(mpc) {}

  void configure(Context& ctx) override {
    ctx_ = &ctx;
    if (use_mpc_) {
      mpc_options_.max_speed_mps = 3.0;  // the planner's v_max: the MPC governs its reference to it
      ctx.params(mpc_options_);
      hover_thrust_n_ = mpc_options_.mass_kg * mpc_options_.gravity_mps2;
    } else {
      ctx.params(geometric_options_);
      hover_thrust_n_ = geometric_options_.mass_kg * geometric_options_.gravity_mps2;
    }
    stale_after_ns_ = static_cast<std::int64_t>(ctx.param("stale_after_s", 0.2,
                                                          "odometry older than this is not trusted [s]",
                                                          Bounds::range(0.01, 10)) *
                                                1e9);
    const double rate = ctx.param("rate_hz", 50.0, "control rate [Hz]", Bounds::range(1, 1000));
    command_ =
        ctx.publisher<canopy_msgs::msg::AttitudeThrust>("command", "attitude and thrust for the vehicle");
    ctx.subscribe<canopy_msgs::msg::ReferenceUpdate>(
        "reference", [this](const canopy_msgs::msg::ReferenceUpdate& r) { on_reference(r); },
        SubscribeOptions{
            .queue_depth = 2, .required = false, .description = "odometry + anchored trajectory"});
    ctx.subscribe<nav_msgs::msg::Odometry>(
        "odometry", [this](const nav_msgs::msg::Odometry& o) { on_odometry(o); },
        SubscribeOptions{.queue_depth = 2, .required = false, .description = "state estimate"});
    ctx.subscribe<canopy_msgs::msg::Trajectory>(
        "trajectory", [this](const canopy_msgs::msg::Trajectory& t) { on_trajectory(t); },
        SubscribeOptions{.queue_depth = 2, .required = false, .description = "reference trajectory"});
    ctx.timer("control", period_of_rate(rate), [this] { control(); });
  }

  void start() override {
    if (use_mpc_) mpc_.emplace(mpc_options_);
    std::string error;
    if (!use_mpc_ && !geometric_options_.IsValid(&error)) throw std::invalid_argument(error);
  }

 private:
  void on_reference(const canopy_msgs::msg::ReferenceUpdate& r) {
    on_odometry(r.odometry());
    on_trajectory(r.trajectory());
  }

  void on_odometry(const nav_msgs::msg::Odometry& odometry) {
    if (auto s = state_from(odometry)) {
      state_ = s;
      state_stamp_ns_ = msgs::from_msg(odometry.header().stamp()).ns;
      if (!trajectory_ && !hold_) hold_ = ReferenceTrajectory::hold(hold_point(*s));
    } else {
      ctx_->log().warn("rejected odometry with non-finite values");
    }
  }

  void on_trajectory(const canopy_msgs::msg::Trajectory& trajectory) {
    if (trajectory.states().empty()) return;  // no plan yet
    if (auto t = trajectory_from(trajectory)) {
      trajectory_ = std::move(t);
    } else {
      ctx_->log().warn("rejected a trajectory with non-finite values or non-increasing times");
    }
  }

  static ReferencePoint hold_point(const VehicleState& s) {
    ReferencePoint p;
    p.position = s.position;
    p.yaw = euler_zyx(s.attitude.normalized().toRotationMatrix()).yaw;
    return p;
  }

  void control() {
    const std::int64_t now = ctx_->now().ns;
    canopy_msgs::msg::AttitudeThrust out;
    out.header().stamp(msgs::to_msg(Time{now}));
    out.header().frame_id("W");
    const bool fresh = state_ && now - state_stamp_ns_ <= stale_after_ns_;
    if (!was_fresh_ || fresh != *was_fresh_) {  // say where we stand at the first tick and on every change
      if (!fresh)
        ctx_->log().warn(state_ ? "odometry is stale: hovering" : "no odometry yet: hovering");
      else
        ctx_->log().info("odometry received: tracking");
      was_fresh_ = fresh;
    }
    if (!fresh) {
      // Level at the last known yaw, hover thrust: the safest thing without a state.
      const double yaw = state_ ? hold_point(*state_).yaw : 0.0;
      out.attitude(msgs::to_quaternion(Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()))));
      out.thrust(hover_thrust_n_);
      command_.publish(std::move(out));
      return;
    }
    const ReferenceTrajectory& reference = trajectory_ ? *trajectory_ : *hold_;
    AttitudeCommand c;
    auto timer = ctx_->time_stage("control");
    if (use_mpc_) {
      MpcReport report;
      c = mpc_->solve(*state_, reference.window(now, mpc_options_.horizon, mpc_options_.step_s), &report);
      if (!report.converged)
        ctx_->log().warn("MPC QP did not converge in ", report.iterations,
                         " iterations; using its feasible iterate");
    } else {
      c = geometric_control(geometric_options_, *state_, reference.at(now));
    }
    out.attitude(msgs::to_quaternion(c.attitude()));
    out.thrust(c.thrust_n);
    command_.publish(std::move(out));
  }

  const bool use_mpc_;
  Context* ctx_ = nullptr;
  double hover_thrust_n_ = 1.5 * 9.81;
  LinearMpcOptions mpc_options_;
  GeometricControllerOptions geometric_options_;
  std::optional<LinearMpc> mpc_;
  std::int64_t stale_after_ns_ = 200'000'000;
  std::optional<VehicleState> state_;
  std::int64_t state_stamp_ns_ = 0;
  std::optional<bool> was_fresh_;
  std::optional<ReferenceTrajectory> trajectory_, hold_;
  Publisher<canopy_msgs::msg::AttitudeThrust> command_;
};

struct LinearMpcComponent final : ControllerComponent {
  LinearMpcComponent() : ControllerComponent(true) {}
};
struct GeometricControllerComponent final : ControllerComponent {
  GeometricControllerComponent() : ControllerComponent(false) {}
};

}  // namespace canopy::mpc

CANOPY_REGISTER_COMPONENT(canopy::mpc::LinearMpcComponent, "mpc.linear",
                          "Linear MPC (Tzoumanikas et al. 2019) producing attitude and thrust");
CANOPY_REGISTER_COMPONENT(canopy::mpc::GeometricControllerComponent, "control.geometric",
                          "SE(3) geometric tracking controller (Lee et al. 2010), same ports as mpc.linear");
