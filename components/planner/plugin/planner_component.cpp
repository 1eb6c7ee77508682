// planner.ompl — OMPL planning over the submap subset P (Section III-F of the paper).
//   inputs:  goal         (geometry_msgs/msg/PoseStamped): the mission's goal in W; its
//                         heading is the way on past it (looked towards before it)
//            odometry     (nav_msgs/msg/Odometry): the vehicle's estimated state
//            update       (canopy_msgs/msg/EstimatorUpdate): keyframes and covisibility edges
//            submaps      (canopy_msgs/msg/Submap): submap contents, cached by (id, version)
//            submap_poses (canopy_msgs/msg/SubmapPoses): submaps moved by re-estimation
//            anchored     (canopy_msgs/msg/Trajectory, optional): the current plan as trajectory
//                         anchoring moved it, which validity checks and the next plan start from
//   outputs: trajectory   (canopy_msgs/msg/Trajectory): every accepted plan (or hover)
//            path         (nav_msgs/msg/Path): the same for viewers
//            status       (canopy_msgs/msg/PlannerStatus): every planning attempt
// Decisions (when to replan, sub-goals, hover) are the core's Replanner, checked at rate_hz.
#include <chrono>
#include <cmath>

#include "canopy/component.hpp"
#include "canopy/msgs/canopy_msgs/EstimatorUpdate.hpp"
#include "canopy/msgs/canopy_msgs/PlannerStatus.hpp"
#include "canopy/msgs/canopy_msgs/Submap.hpp"
#include "canopy/msgs/canopy_msgs/SubmapPoses.hpp"
#include "canopy/msgs/canopy_msgs/Trajectory.hpp"
#include "canopy/msgs/eigen.hpp"
#include "canopy/msgs/geometry_msgs/PoseStamped.hpp"
#include "canopy/msgs/nav_msgs/Odometry.hpp"
#include "canopy/msgs/nav_msgs/Path.hpp"
#include "canopy/msgs/stamp.hpp"
#include "canopy/planner/replanner.hpp"

namespace canopy::planner {

namespace {

// Heading of a body rotation about W's z axis (the planner's yaw).
double yaw_of(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

}  // namespace

class PlannerComponent final : public Component {
 public:
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    ReplannerOptions& o = options_;
    ctx.params(o);
    seed_ = static_cast<std::uint32_t>(
        ctx.param<int>("seed", 1, "OMPL's random seed", Bounds::range(1, 2147483647)));
    const double rate =
        ctx.param("rate_hz", 5.0, "decide about replanning this often [Hz]", Bounds::range(0.1, 100));
    std::string error;
    if (!o.IsValid(&error)) throw std::invalid_argument(error);

    trajectory_out_ =
        ctx.publisher<canopy_msgs::msg::Trajectory>("trajectory", "time-parametrised reference in W");
    path_out_ = ctx.publisher<nav_msgs::msg::Path>("path", "the trajectory as a path, for viewers");
    status_out_ = ctx.publisher<canopy_msgs::msg::PlannerStatus>("status", "every planning attempt");
    ctx.subscribe<geometry_msgs::msg::PoseStamped>(
        "goal", [this](const geometry_msgs::msg::PoseStamped& g) { on_goal(g); },
        SubscribeOptions{.description = "goal in W"});
    ctx.subscribe<nav_msgs::msg::Odometry>(
        "odometry", [this](const nav_msgs::msg::Odometry& o) { on_odometry(o); },
        SubscribeOptions{.queue_depth = 1, .description = "vehicle state (the latest is enough)"});
    ctx.subscribe<canopy_msgs::msg::EstimatorUpdate>(
        "update", [this](const canopy_msgs::msg::EstimatorUpdate& u) { on_update(u); },
        SubscribeOptions{
            .queue_depth = 50, .policy = QueuePolicy::block, .description = "keyframes, covisibility"});
    ctx.subscribe<canopy_msgs::msg::Submap>(
        "submaps", [this](const canopy_msgs::msg::Submap& m) { on_submap(m); },
        SubscribeOptions{.queue_depth = 20, .policy = QueuePolicy::block, .description = "submap contents"});
    ctx.subscribe<canopy_msgs::msg::SubmapPoses>(
        "submap_poses", [this](const canopy_msgs::msg::SubmapPoses& p) { on_poses(p); },
        SubscribeOptions{.queue_depth = 10, .description = "submap poses"});
    ctx.subscribe<canopy_msgs::msg::Trajectory>(
        "anchored", [this](const canopy_msgs::msg::Trajectory& t) { on_anchored(t); },
        SubscribeOptions{
            .queue_depth = 1, .required = false, .description = "the plan as anchoring moved it"});
    ctx.timer("plan", period_of_rate(rate), [this] { plan(); });
  }

  void start() override {
    seed_planning(seed_);
    replanner_.emplace(options_);
  }

  void stop() override {
    ctx_->log().info(attempts_, " planning attempts, ", plans_, " plans, ", failures_, " without a solution");
  }

 private:
  void on_goal(const geometry_msgs::msg::PoseStamped& goal) {
    const Eigen::Vector3d p = msgs::to_eigen(goal.pose().position());
    if (!p.allFinite()) {
      ctx_->log().warn("ignored a goal with non-finite coordinates on input 'goal'");
      return;
    }
    // The way on past the goal: the heading of the goal's orientation (none for a
    // quaternion that is not one, e.g. all zeros).
    const Eigen::Quaterniond q = msgs::to_eigen(goal.pose().orientation());
    std::optional<Eigen::Vector3d> onward;
    if (q.coeffs().allFinite() && q.norm() > 1e-6) onward = q.normalized() * Eigen::Vector3d::UnitX();
    replanner_->set_goal(p, onward);
  }

  void on_odometry(const nav_msgs::msg::Odometry& odometry) {
    const Eigen::Isometry3d T_WS = msgs::to_eigen(odometry.pose().pose());
    const Eigen::Vector3d v_W = T_WS.linear() * msgs::to_eigen(odometry.twist().twist().linear());
    if (!T_WS.matrix().allFinite() || !v_W.allFinite()) {
      ctx_->log().warn("ignored odometry with non-finite values on input 'odometry'");
      return;
    }
    position_ = T_WS.translation();
    velocity_ = v_W;
    yaw_ = yaw_of(T_WS.linear());
    have_state_ = true;
  }

  void on_update(const canopy_msgs::msg::EstimatorUpdate& update) {
    auto& graph = replanner_->covisibility();
    for (const auto& s : update.changed_states()) {
      if (!s.keyframe()) continue;
      graph.add_keyframe(s.id());
      if (!current_keyframe_ || s.id() > *current_keyframe_) current_keyframe_ = s.id();
    }
    for (const auto& e : update.covisibility()) graph.add_edge(e.from_id(), e.to_id());
    if (current_keyframe_) replanner_->set_current_keyframe(*current_keyframe_);
  }

  void on_submap(const canopy_msgs::msg::Submap& submap) {
    if (!submap.octomap().binary() || submap.octomap().id() != "OcTree") {
      drop(submap, std::string("only binary octomaps of id OcTree are supported, got ") +
                       (submap.octomap().binary() ? "binary" : "full") + " '" + submap.octomap().id() + "'");
      return;
    }
    const auto& data = submap.octomap().data();
    const auto began = std::chrono::steady_clock::now();
    try {
      replanner_->space().set_submap(
          submap.id(), submap.anchor_state_id(), submap.version(), msgs::to_eigen(submap.pose()),
          std::string_view(reinterpret_cast<const char*>(data.data()), data.size()),
          submap.octomap().resolution());
    } catch (const std::invalid_argument& e) {  // a bad sample, not a planner failure
      drop(submap, e.what());
      return;
    }
    ctx_->log().debug(
        "submap ", submap.id(), " version ", submap.version(), " (", data.size(), " bytes): ",
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - began).count(), " ms");
  }

  // The sample is dropped; the planner goes on with the submaps it has.
  void drop(const canopy_msgs::msg::Submap& submap, const std::string& why) {
    if (log_this_occurrence(++submaps_dropped_))
      ctx_->log().warn("dropped submap ", submap.id(), " version ", submap.version(),
                       " (input 'submaps'): ", why, " (", submaps_dropped_, " dropped so far)");
  }

  void on_anchored(const canopy_msgs::msg::Trajectory& anchored) {
    std::vector<TrajectoryState> states;
    states.reserve(anchored.states().size());
    for (const auto& s : anchored.states()) {
      TrajectoryState state;
      state.t = s.t();
      state.position = msgs::to_eigen(s.position());
      state.velocity = msgs::to_eigen(s.velocity());
      state.acceleration = msgs::to_eigen(s.acceleration());
      state.yaw = yaw_of(msgs::to_eigen(s.orientation()).normalized().toRotationMatrix());
      if (!std::isfinite(state.t) || !state.position.allFinite() || !state.velocity.allFinite() ||
          !state.acceleration.allFinite() || !std::isfinite(state.yaw)) {
        ctx_->log().warn("ignored anchored trajectory ", anchored.plan_id(),
                         ": non-finite values (input 'anchored')");
        return;
      }
      states.push_back(state);
    }
    replanner_->set_anchored(anchored.plan_id(), std::move(states));
  }

  void on_poses(const canopy_msgs::msg::SubmapPoses& poses) {
    for (const auto& p : poses.submaps()) replanner_->set_submap_pose(p.id(), msgs::to_eigen(p.pose()));
  }

  void plan() {
    if (!have_state_) return;
    const Time now = ctx_->now();
    const auto report = replanner_->step(now.ns, position_, velocity_, yaw_);
    if (!report) return;
    ++attempts_;
    if (report->outcome != PlanOutcome::solved) ++failures_;
    publish_status(*report, now);
    const auto& planned = replanner_->trajectory();
    ctx_->log().debug("plan (", name_of(report->reason), "): ", name_of(report->outcome), ", accepted ",
                      report->accepted, ", from ", position_.transpose(), " to ",
                      (planned ? planned->target : Eigen::Vector3d::Zero()).transpose(),
                      report->to_subgoal ? " (sub-goal)" : "", ", ", report->length_m, " m, ",
                      report->planning_ms, " ms, P = ", report->submaps_in_subset, " submaps");
    if (!report->accepted) return;
    ++plans_;
    if (report->outcome != PlanOutcome::solved && (failures_ <= 3 || failures_ % 50 == 0)) {
      if (report->turned_to_look) {
        ctx_->log().warn(
            "planning (", name_of(report->reason),
            "): nothing reachable in known free space is closer to the goal; turning towards it (", failures_,
            " failures so far)");
      } else {
        ctx_->log().warn("planning (", name_of(report->reason), ") failed: ", name_of(report->outcome),
                         "; hovering (", failures_, " failures so far)");
      }
    }
    publish_trajectory(*replanner_->trajectory());
  }

  void publish_status(const PlanningReport& r, Time now) {
    canopy_msgs::msg::PlannerStatus s;
    s.header().stamp(msgs::to_msg(now));
    s.header().frame_id("W");
    s.plan_id(replanner_->trajectory() ? replanner_->trajectory()->plan_id : 0);
    s.reason(std::string(name_of(r.reason)));
    s.outcome(std::string(name_of(r.outcome)));
    s.accepted(r.accepted);
    s.to_subgoal(r.to_subgoal);
    s.turned_to_look(r.turned_to_look);
    s.planning_ms(r.planning_ms);
    s.first_solution_ms(r.first_solution_ms);
    s.path_length_m(r.length_m);
    s.attempts(static_cast<std::uint32_t>(r.attempts));
    s.submaps_in_subset(static_cast<std::uint32_t>(r.submaps_in_subset));
    status_out_.publish(std::move(s));
  }

  void publish_trajectory(const PlannedTrajectory& planned) {
    canopy_msgs::msg::Trajectory trajectory;
    trajectory.header().stamp(msgs::to_msg(Time{planned.start_ns}));
    trajectory.header().frame_id("W");
    trajectory.plan_id(planned.plan_id);
    trajectory.keyframes(planned.keyframes);
    nav_msgs::msg::Path path;
    path.header(trajectory.header());
    for (const TrajectoryState& s : planned.states) {
      canopy_msgs::msg::TrajectoryState state;
      state.t(s.t);
      state.position(msgs::to_point(s.position));
      state.orientation(
          msgs::to_quaternion(Eigen::Quaterniond(Eigen::AngleAxisd(s.yaw, Eigen::Vector3d::UnitZ()))));
      state.velocity(msgs::to_vector3(s.velocity));
      state.acceleration(msgs::to_vector3(s.acceleration));
      trajectory.states().push_back(state);
      geometry_msgs::msg::PoseStamped pose;
      pose.header().stamp(msgs::to_msg(Time{planned.start_ns + static_cast<std::int64_t>(s.t * 1e9)}));
      pose.header().frame_id("W");
      pose.pose().position(state.position());
      pose.pose().orientation(state.orientation());
      path.poses().push_back(pose);
    }
    trajectory_out_.publish(std::move(trajectory));
    if (path_out_.has_subscribers()) path_out_.publish(std::move(path));
  }

  Context* ctx_ = nullptr;
  ReplannerOptions options_;
  std::uint32_t seed_ = 1;
  std::optional<Replanner> replanner_;
  std::optional<std::uint64_t> current_keyframe_;
  std::uint64_t submaps_dropped_ = 0;
  bool have_state_ = false;
  Eigen::Vector3d position_ = Eigen::Vector3d::Zero(), velocity_ = Eigen::Vector3d::Zero();
  double yaw_ = 0;
  std::uint64_t attempts_ = 0, plans_ = 0, failures_ = 0;
  Publisher<canopy_msgs::msg::Trajectory> trajectory_out_;
  Publisher<nav_msgs::msg::Path> path_out_;
  Publisher<canopy_msgs::msg::PlannerStatus> status_out_;
};

}  // namespace canopy::planner

CANOPY_REGISTER_COMPONENT(
    canopy::planner::PlannerComponent, "planner.ompl",
    "OMPL planning (Informed RRT* by default) over the covisible submaps, with sub-goals");
