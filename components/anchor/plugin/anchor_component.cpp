// anchor.none | anchor.rigid | anchor.elastic — trajectory anchoring (Section III-F).
//   inputs:  trajectory (canopy_msgs/msg/Trajectory): the planner's reference, in W
//            update     (canopy_msgs/msg/EstimatorUpdate): re-estimated states
//            odometry   (nav_msgs/msg/Odometry): the latest estimate
//   outputs: reference  (canopy_msgs/msg/ReferenceUpdate): every odometry together with the
//                       trajectory deformed to the same estimates
//            anchored   (canopy_msgs/msg/Trajectory): the deformed trajectory, when it changes (the
//                       planner continues from what the vehicle flies, not from what it planned)
//            path       (nav_msgs/msg/Path): the deformed trajectory, when it changes, for viewers
// The trajectory is re-deformed only when an update changed states it is anchored to.
#include <chrono>

#include "canopy/anchor/trajectory_anchor.hpp"
#include "canopy/component.hpp"
#include "canopy/msgs/canopy_msgs/EstimatorUpdate.hpp"
#include "canopy/msgs/canopy_msgs/ReferenceUpdate.hpp"
#include "canopy/msgs/canopy_msgs/Trajectory.hpp"
#include "canopy/msgs/eigen.hpp"
#include "canopy/msgs/nav_msgs/Odometry.hpp"
#include "canopy/msgs/nav_msgs/Path.hpp"
#include "canopy/msgs/stamp.hpp"

namespace canopy::anchor {

template <Strategy kStrategy>
class AnchorComponent final : public Component {
 public:
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    options_.strategy = kStrategy;
    if constexpr (kStrategy == Strategy::elastic) ctx.params(options_);
    reference_out_ =
        ctx.publisher<canopy_msgs::msg::ReferenceUpdate>("reference", "odometry + anchored trajectory");
    anchored_out_ =
        ctx.publisher<canopy_msgs::msg::Trajectory>("anchored", "the anchored trajectory, when it changes");
    path_out_ = ctx.publisher<nav_msgs::msg::Path>("path", "the anchored trajectory, for viewers");
    ctx.subscribe<canopy_msgs::msg::Trajectory>(
        "trajectory", [this](const canopy_msgs::msg::Trajectory& t) { on_trajectory(t); },
        SubscribeOptions{
            .queue_depth = 4, .policy = QueuePolicy::block, .description = "planned trajectory"});
    ctx.subscribe<canopy_msgs::msg::EstimatorUpdate>(
        "update", [this](const canopy_msgs::msg::EstimatorUpdate& u) { on_update(u); },
        SubscribeOptions{
            .queue_depth = 50, .policy = QueuePolicy::block, .description = "re-estimated states"});
    ctx.subscribe<nav_msgs::msg::Odometry>(
        "odometry", [this](const std::shared_ptr<const nav_msgs::msg::Odometry>& o) { on_odometry(*o); },
        SubscribeOptions{.queue_depth = 4, .description = "latest estimate"});
  }

  void start() override { anchor_ = make_anchor(options_); }

  void stop() override { ctx_->log().info(trajectories_, " trajectories, ", deformations_, " deformations"); }

 private:
  void on_trajectory(const canopy_msgs::msg::Trajectory& trajectory) {
    std::vector<ReferenceState> states;
    for (const auto& s : trajectory.states()) {
      ReferenceState r;
      r.t = s.t();
      r.position = msgs::to_eigen(s.position());
      r.orientation = msgs::to_eigen(s.orientation()).normalized();
      r.velocity = msgs::to_eigen(s.velocity());
      r.acceleration = msgs::to_eigen(s.acceleration());
      if (!std::isfinite(r.t) || !r.position.allFinite() || !r.orientation.coeffs().allFinite() ||
          !r.velocity.allFinite() || !r.acceleration.allFinite()) {
        ctx_->log().warn("rejected trajectory ", trajectory.plan_id(),
                         ": non-finite values (input 'trajectory')");
        return;
      }
      states.push_back(r);
    }
    header_ = trajectory.header();
    plan_id_ = trajectory.plan_id();
    planned_in_ = trajectory.keyframes();
    {
      auto timer = ctx_->time_stage("anchoring");
      anchor_->set_trajectory(std::move(states), states_, planned_in_);
    }
    ++trajectories_;
    rebuild_message();
  }

  void on_update(const canopy_msgs::msg::EstimatorUpdate& update) {
    std::vector<EstimatedState> changed;
    std::vector<std::uint64_t> ids;
    for (const auto& s : update.changed_states()) {
      const Eigen::Isometry3d T_WS = msgs::to_eigen(s.pose());
      if (!T_WS.matrix().allFinite()) continue;
      changed.push_back({s.id(), T_WS, s.keyframe()});
      ids.push_back(s.id());
    }
    states_.update(changed);
    const auto began = std::chrono::steady_clock::now();
    bool deformed = false;
    {
      auto timer = ctx_->time_stage("trajectory update");
      deformed = anchor_->update(states_, ids);
    }
    if (deformed) {
      ++deformations_;
      if (update.loop_closure())
        ctx_->log().debug(
            "deformed trajectory ", plan_id_, " after a loop closure in ",
            std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - began).count(),
            " us");
      rebuild_message();
    }
  }

  void on_odometry(const nav_msgs::msg::Odometry& odometry) {
    canopy_msgs::msg::ReferenceUpdate out;
    out.header(odometry.header());
    out.odometry(odometry);
    out.trajectory(message_);
    reference_out_.publish(std::move(out));
  }

  void rebuild_message() {
    message_ = canopy_msgs::msg::Trajectory();
    message_.header(header_);
    message_.plan_id(plan_id_);
    message_.keyframes(planned_in_);
    nav_msgs::msg::Path path;
    path.header(header_);
    for (const ReferenceState& r : anchor_->trajectory()) {
      canopy_msgs::msg::TrajectoryState s;
      s.t(r.t);
      s.position(msgs::to_point(r.position));
      s.orientation(msgs::to_quaternion(r.orientation));
      s.velocity(msgs::to_vector3(r.velocity));
      s.acceleration(msgs::to_vector3(r.acceleration));
      message_.states().push_back(s);
      if (path_out_.has_subscribers()) {
        geometry_msgs::msg::PoseStamped pose;
        pose.header().stamp(
            msgs::to_msg(Time{msgs::from_msg(header_.stamp()).ns + static_cast<std::int64_t>(r.t * 1e9)}));
        pose.header().frame_id(header_.frame_id());
        pose.pose().position(s.position());
        pose.pose().orientation(s.orientation());
        path.poses().push_back(pose);
      }
    }
    if (path_out_.has_subscribers()) path_out_.publish(std::move(path));
    if (anchored_out_.has_subscribers()) anchored_out_.publish(message_);
  }

  Context* ctx_ = nullptr;
  AnchorOptions options_;
  EstimatorStates states_;
  std::unique_ptr<TrajectoryAnchor> anchor_;
  std_msgs::msg::Header header_;
  std::uint64_t plan_id_ = 0;
  std::vector<std::uint64_t> planned_in_;  // the trajectory's K
  canopy_msgs::msg::Trajectory message_;
  std::uint64_t trajectories_ = 0, deformations_ = 0;
  Publisher<canopy_msgs::msg::ReferenceUpdate> reference_out_;
  Publisher<canopy_msgs::msg::Trajectory> anchored_out_;
  Publisher<nav_msgs::msg::Path> path_out_;
};

}  // namespace canopy::anchor

CANOPY_REGISTER_COMPONENT(canopy::anchor::AnchorComponent<canopy::anchor::Strategy::none>, "anchor.none",
                          "The planned trajectory unchanged by re-estimation (no adaptation), with odometry");
CANOPY_REGISTER_COMPONENT(canopy::anchor::AnchorComponent<canopy::anchor::Strategy::rigid>, "anchor.rigid",
                          "The trajectory moved rigidly by the newest state's correction (Liu et al. 2022)");
CANOPY_REGISTER_COMPONENT(
    canopy::anchor::AnchorComponent<canopy::anchor::Strategy::elastic>, "anchor.elastic",
    "The trajectory tied to its S nearest estimator states, deformed with them (the paper)");
