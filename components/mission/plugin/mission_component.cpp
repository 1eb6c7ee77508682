// mission.waypoints | mission.lawnmower | mission.lawnmower_modified | mission.out_and_back
//   inputs:  odometry   (nav_msgs/msg/Odometry): the estimated state (goals are in W)
//            sim_status (canopy_msgs/msg/SimStatus, optional): a collision fails the mission
//   outputs: goal       (geometry_msgs/msg/PoseStamped): the current goal, on change and every
//                       republish_s (for late subscribers); its heading is the way on
//            status     (canopy_msgs/msg/MissionStatus): progress at rate_hz, and the outcome
// At the end the run stops: success when every goal was reached without collision.
#include <chrono>
#include <cmath>
#include <functional>
#include <optional>

#include "canopy/component.hpp"
#include "canopy/mission/mission.hpp"
#include "canopy/msgs/canopy_msgs/MissionStatus.hpp"
#include "canopy/msgs/canopy_msgs/SimStatus.hpp"
#include "canopy/msgs/eigen.hpp"
#include "canopy/msgs/geometry_msgs/PoseStamped.hpp"
#include "canopy/msgs/nav_msgs/Odometry.hpp"
#include "canopy/msgs/stamp.hpp"

namespace canopy::mission {

// The common part; a subclass declares its parameters and returns its goals.
class MissionComponent : public Component {
 public:
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    ctx.params(options_);
    stop_at_end_ = ctx.param("stop_at_end", true, "stop the run when the mission ends");
    const double rate = ctx.param("rate_hz", 5.0, "check progress this often [Hz]", Bounds::range(0.1, 1000));
    republish_ns_ =
        static_cast<std::int64_t>(ctx.param("republish_s", 1.0, "send the current goal again this often [s]",
                                            Bounds::range(0.01, 1e6)) *
                                  1e9);
    goals_ = declare_goals(ctx);
    tracker_.emplace(goals_, options_);  // validates the goals

    goal_out_ = ctx.publisher<geometry_msgs::msg::PoseStamped>("goal", "current goal in W");
    status_out_ = ctx.publisher<canopy_msgs::msg::MissionStatus>("status", "progress and outcome");
    ctx.subscribe<nav_msgs::msg::Odometry>(
        "odometry",
        [this](const nav_msgs::msg::Odometry& o) {
          position_ = msgs::to_eigen(o.pose().pose().position());
          have_position_ = true;
        },
        SubscribeOptions{.queue_depth = 1, .description = "estimated state"});
    ctx.subscribe<canopy_msgs::msg::SimStatus>(
        "sim_status", [this](const canopy_msgs::msg::SimStatus& s) { collisions_ = s.collisions(); },
        SubscribeOptions{.queue_depth = 1, .description = "collisions from the simulator (optional)"});
    ctx.timer("progress", period_of_rate(rate), [this] { check(); });
  }

  void start() override {
    tracker_.emplace(goals_, options_);
    ctx_->log().info(goals_.size(), " goals");
  }

 protected:
  virtual std::vector<Eigen::Vector3d> declare_goals(Context& ctx) = 0;

 private:
  void check() {
    if (!have_position_ || ended_) return;
    const Time now = ctx_->now();
    const MissionProgress p = tracker_->update(now.seconds(), position_, collisions_);
    if (!p.message.empty() && p.state == MissionState::running) ctx_->log().info(p.message);
    if (p.goal_changed || (p.state == MissionState::running && now.ns - last_goal_ns_ >= republish_ns_)) {
      publish_goal(p.goal, now);
    }
    publish_status(p, now);
    if (p.state == MissionState::running) return;
    ended_ = true;
    const bool failed = p.state == MissionState::failed;
    if (failed) {
      ctx_->log().error("mission failed: ", p.message);
    } else {
      ctx_->log().info("mission completed: ", p.message);
    }
    if (stop_at_end_)
      ctx_->request_stop(std::string("mission ") + (failed ? "failed: " : "completed: ") + p.message, failed);
  }

  void publish_goal(std::size_t index, Time now) {
    last_goal_ns_ = now.ns;
    const Eigen::Vector3d& goal = goals_[index];
    const double yaw = goal_heading(goals_, index, position_);
    geometry_msgs::msg::PoseStamped m;
    m.header().stamp(msgs::to_msg(now));
    m.header().frame_id("W");
    m.pose().position(msgs::to_point(goal));
    m.pose().orientation(
        msgs::to_quaternion(Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()))));
    goal_out_.publish(std::move(m));
  }

  void publish_status(const MissionProgress& p, Time now) {
    canopy_msgs::msg::MissionStatus s;
    s.header().stamp(msgs::to_msg(now));
    s.header().frame_id("W");
    s.state(static_cast<std::uint8_t>(p.state));
    s.goals_reached(static_cast<std::uint32_t>(p.reached));
    s.goals_total(static_cast<std::uint32_t>(p.total));
    s.current_goal(msgs::to_point(goals_[p.goal]));
    s.message(p.message);
    status_out_.publish(std::move(s));
  }

  Context* ctx_ = nullptr;
  MissionOptions options_;
  bool stop_at_end_ = true;
  std::int64_t republish_ns_ = 1'000'000'000, last_goal_ns_ = 0;
  std::vector<Eigen::Vector3d> goals_;
  std::optional<MissionTracker> tracker_;
  Eigen::Vector3d position_ = Eigen::Vector3d::Zero();
  bool have_position_ = false, ended_ = false;
  std::uint32_t collisions_ = 0;
  Publisher<geometry_msgs::msg::PoseStamped> goal_out_;
  Publisher<canopy_msgs::msg::MissionStatus> status_out_;
};

class WaypointsMission final : public MissionComponent {
  std::vector<Eigen::Vector3d> declare_goals(Context& ctx) override {
    const auto xyz =
        ctx.param("waypoints", std::vector<double>{10, 0, 1.5},
                  "goals in W as a flat list x, y, z, x, y, z, … [m]", Bounds{.length_multiple = 3});
    std::vector<Eigen::Vector3d> goals;
    for (std::size_t i = 0; i < xyz.size(); i += 3) goals.emplace_back(xyz[i], xyz[i + 1], xyz[i + 2]);
    return goals;
  }
};

LawnmowerOptions lawnmower_params(Context& ctx) {
  LawnmowerOptions o;
  ctx.params(o);
  return o;
}

class LawnmowerMission final : public MissionComponent {
  std::vector<Eigen::Vector3d> declare_goals(Context& ctx) override {
    return lawnmower(lawnmower_params(ctx));
  }
};

class ModifiedLawnmowerMission final : public MissionComponent {
  std::vector<Eigen::Vector3d> declare_goals(Context& ctx) override {
    return lawnmower_modified(lawnmower_params(ctx));
  }
};

class OutAndBackMission final : public MissionComponent {
  std::vector<Eigen::Vector3d> declare_goals(Context& ctx) override {
    OutAndBackOptions o;
    ctx.params(o);
    return out_and_back(o);
  }
};

}  // namespace canopy::mission

CANOPY_REGISTER_COMPONENT(canopy::mission::WaypointsMission, "mission.waypoints", "Fly a list of goals in W");
CANOPY_REGISTER_COMPONENT(canopy::mission::LawnmowerMission, "mission.lawnmower",
                          "Lawnmower coverage: lanes along x, spaced across y");
CANOPY_REGISTER_COMPONENT(
    canopy::mission::ModifiedLawnmowerMission, "mission.lawnmower_modified",
    "Lawnmower that revisits the previous lane to trigger loop closures (the paper's variant)");
CANOPY_REGISTER_COMPONENT(canopy::mission::OutAndBackMission, "mission.out_and_back",
                          "80 m out, back to the start, out again: the anchoring benchmark");
