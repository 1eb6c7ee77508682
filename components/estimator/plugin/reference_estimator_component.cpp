// estimator.truth — ground truth as the estimate: keyframes by distance/rotation,
//                   covisibility from camera frustum overlap, no drift.
// estimator.drift — the same plus seeded drift growing with distance travelled and
//                   simulated loop closures that re-estimate old keyframes.
// Both are stand-ins for estimator.vislam that never look at images.
//   inputs:  truth (nav_msgs/msg/Odometry, from sim.forest: pose of S in W, twist in S)
//            frames (canopy_msgs/msg/StereoFrame, optional): when bound, one update per frame
//            stamped exactly like it (truth interpolated), as a real estimator does; its
//            left_info is the camera covisibility and loop closures compare
//            tf_static (tf2_msgs/msg/TFMessage, with frames): the camera's mount in S
//   Without frames there are no covisibility edges and no loop closures.
//   outputs: odometry (nav_msgs/msg/Odometry) at the truth rate: the current estimate
//            update (canopy_msgs/msg/EstimatorUpdate) per frame, or at update_rate_hz without
//            frames: latest and changed states, new covisibility edges, loop-closure flag
#include <algorithm>
#include <cmath>

#include <deque>
#include "canopy/component.hpp"
#include "canopy/estimator/reference_estimator.hpp"
#include "canopy/msgs/canopy_msgs/EstimatorUpdate.hpp"
#include "canopy/msgs/canopy_msgs/StereoFrame.hpp"
#include "canopy/msgs/eigen.hpp"
#include "canopy/msgs/nav_msgs/Odometry.hpp"
#include "canopy/msgs/stamp.hpp"
#include "canopy/msgs/stereo_frame.hpp"
#include "canopy/msgs/tf2_msgs/TFMessage.hpp"
#include "canopy/msgs/transforms.hpp"

namespace canopy::estimator {

namespace {

canopy_msgs::msg::StateEstimate state_message(const StateRecord& s) {
  canopy_msgs::msg::StateEstimate m;
  m.id(s.id);
  m.stamp(msgs::to_msg(Time{s.stamp_ns}));
  m.pose(msgs::to_pose(s.T_WS));
  m.velocity(msgs::to_vector3(s.velocity_W));
  m.keyframe(s.keyframe);
  return m;
}

}  // namespace

class ReferenceEstimatorComponent : public Component {
 public:
  explicit ReferenceEstimatorComponent(bool drift) : drift_(drift) {}

  void configure(Context& ctx) override {
    ctx_ = &ctx;
    ReferenceEstimatorOptions& o = options_;
    ctx.params(o);
    if (drift_) {
      // The stand-in's defaults: drift like a VIO's (1 % of distance, a little heading).
      o.drift_fraction = 0.01;
      o.yaw_drift_deg_per_m = 0.005;
      ctx.params_of([&](auto&& visit) { o.visit_drift_fields(visit); });
    }
    mount_timeout_s_ = ctx.param("mount_timeout_s", 5.0,
                                 "an error when the camera's mount has not come on tf_static by then [s]",
                                 Bounds::range(0.01, 600));
    const double rate = ctx.param("update_rate_hz", 15.0, "estimator updates per second (the frame rate)",
                                  Bounds::range(0.1, 1000));
    update_period_ns_ = period_of_rate(rate).count();
    odometry_ = ctx.publisher<nav_msgs::msg::Odometry>("odometry", "current estimate of S in W");
    update_ = ctx.publisher<canopy_msgs::msg::EstimatorUpdate>("update", "states changed by this update");
    ctx.subscribe<nav_msgs::msg::Odometry>(
        "truth", [this](const nav_msgs::msg::Odometry& t) { on_truth(t); },
        SubscribeOptions{.queue_depth = 100, .policy = QueuePolicy::block, .description = "ground truth"});
    ctx.subscribe<canopy_msgs::msg::StereoFrame>(
        "frames", [this](const canopy_msgs::msg::StereoFrame& f) { on_frame(f); },
        SubscribeOptions{.queue_depth = 10,
                         .policy = QueuePolicy::block,
                         .required = false,
                         .description = "camera frames: their stamps are the update times"});
    ctx.subscribe<tf2_msgs::msg::TFMessage>(
        "tf_static",
        [this](const tf2_msgs::msg::TFMessage& m) {
          mounts_->add(m);
          if (camera_) set_camera_when_mounted(*camera_);
          emit_frame_updates();
        },
        SubscribeOptions{.queue_depth = 10,
                         .policy = QueuePolicy::block,
                         .required = false,
                         .description = "the camera's mount (with frames)"});
  }

  void start() override {
    estimator_.emplace(options_);
    frames_bound_ = ctx_->input_bound("frames");
    if (frames_bound_ && !ctx_->input_bound("tf_static"))
      throw std::invalid_argument("input frames needs input tf_static too: the camera's mount in S");
    mounts_.emplace(ctx_->input_topic("tf_static"), seconds_to_duration(mount_timeout_s_),
                    [this](const std::string& note, bool problem) {
                      problem ? ctx_->log().warn(note) : ctx_->log().info(note);
                    });
  }
  void stop() override {
    if (!estimator_) return;
    ctx_->log().info(estimator_->keyframes().size(), " keyframes, ", estimator_->loop_closures(),
                     " loop closures, ", estimator_->distance_travelled_m(), " m travelled, drift at stop ",
                     estimator_->current_drift_m(), " m");
  }

 private:
  struct TruthSample {
    std::int64_t stamp;
    Eigen::Isometry3d T_WS;
    Eigen::Vector3d v_W;
  };

  struct FrameCamera {
    std::string frame_id;
    double focal_px = 0;
    int width = 0, height = 0;
    std::int64_t stamp = 0;
  };

  void on_frame(const canopy_msgs::msg::StereoFrame& frame) {
    const std::int64_t stamp = msgs::from_msg(frame.header().stamp()).ns;
    pending_frames_.push_back(stamp);
    if (!camera_known_) {
      std::string error;
      const msgs::RectifiedPinhole c = msgs::rectified_pinhole(frame, &error);
      if (!error.empty()) throw std::invalid_argument("stereo frame without calibration: " + error);
      camera_ = FrameCamera{frame.header().frame_id(), c.fx, c.width, c.height, stamp};
      set_camera_when_mounted(*camera_);
    }
    emit_frame_updates();
  }

  // Frames wait until their camera's mount has come (the estimator needs it from the first keyframe).
  void set_camera_when_mounted(const FrameCamera& c) {
    if (camera_known_) return;
    const auto T_SC = mounts_->find("S", c.frame_id, Time{c.stamp});
    if (!T_SC) return;
    estimator_->set_camera({c.focal_px, c.width, c.height, *T_SC});
    camera_known_ = true;
    ctx_->log().info("covisibility camera ", c.frame_id, ": ", c.width, "×", c.height, ", f ", c.focal_px,
                     " px, optical axis in S ", msgs::optical_axis_text(*T_SC));
  }

  // Frames whose time the truth has passed: the update at exactly their stamp,
  // interpolated in the recent truth (frames arrive after the truth of their time when
  // rendering or the network delays them).
  void emit_frame_updates() {
    if (!camera_known_) return;
    while (!pending_frames_.empty() && !truth_.empty() && pending_frames_.front() <= truth_.back().stamp) {
      const std::int64_t stamp = pending_frames_.front();
      pending_frames_.pop_front();
      const auto after = std::lower_bound(truth_.begin(), truth_.end(), stamp,
                                          [](const TruthSample& s, std::int64_t t) { return s.stamp < t; });
      if (after == truth_.begin() && after->stamp != stamp) {
        if (log_this_occurrence(++frames_too_old_))
          ctx_->log().warn("frame of ", to_string(Time{stamp}), " is older than the truth kept (",
                           frames_too_old_, " such frames so far): no update for it");
        continue;
      }
      const TruthSample& b = *after;
      const TruthSample& a = after == truth_.begin() ? b : *(after - 1);
      const double w = b.stamp == a.stamp
                           ? 1.0
                           : static_cast<double>(stamp - a.stamp) / static_cast<double>(b.stamp - a.stamp);
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.linear() = Eigen::Quaterniond(a.T_WS.linear())
                       .slerp(w, Eigen::Quaterniond(b.T_WS.linear()))
                       .toRotationMatrix();
      T.translation() = (1 - w) * a.T_WS.translation() + w * b.T_WS.translation();
      const Eigen::Vector3d v = (1 - w) * a.v_W + w * b.v_W;
      std_msgs::msg::Header header;
      header.stamp(msgs::to_msg(Time{stamp}));
      header.frame_id("W");
      publish_update(estimator_->update(stamp, T, v), header);
    }
  }

  void on_truth(const nav_msgs::msg::Odometry& truth) {
    const Eigen::Isometry3d T_WS = msgs::to_eigen(truth.pose().pose());
    const Eigen::Vector3d v_W = T_WS.linear() * msgs::to_eigen(truth.twist().twist().linear());
    const std::int64_t stamp = msgs::from_msg(truth.header().stamp()).ns;
    if (!truth_.empty() && stamp <= truth_.back().stamp) {  // the history stays sorted
      if (log_this_occurrence(++truth_out_of_order_))
        ctx_->log().warn("ignored a truth sample of ", to_string(Time{stamp}),
                         ", not after the previous one (", truth_out_of_order_, " so far)");
      return;
    }
    truth_.push_back(TruthSample{stamp, T_WS, v_W});
    while (truth_.front().stamp < stamp - kTruthKept_ns) truth_.pop_front();
    if (frames_bound_) {
      emit_frame_updates();
    } else if (stamp >= next_update_ns_) {
      next_update_ns_ = (stamp / update_period_ns_ + 1) * update_period_ns_;
      publish_update(estimator_->update(stamp, T_WS, v_W), truth.header());
    }
    nav_msgs::msg::Odometry estimate = truth;
    const Eigen::Isometry3d T_est = estimator_->estimate(T_WS);
    estimate.pose().pose(msgs::to_pose(T_est));
    estimate.twist().twist().linear(
        msgs::to_vector3(T_est.linear().transpose() * estimator_->estimate_velocity(v_W)));
    odometry_.publish(std::move(estimate));
  }

  void publish_update(const EstimateUpdate& u, const std_msgs::msg::Header& header) {
    if (u.loop_closure)  // when, for evaluation (tools/diagnose)
      ctx_->log().info("loop closure: ", u.changed.size(), " states re-estimated, drift now ",
                       estimator_->current_drift_m(), " m");
    canopy_msgs::msg::EstimatorUpdate m;
    m.header(header);
    m.latest(state_message(u.latest));
    for (const auto& s : u.changed) m.changed_states().push_back(state_message(s));
    for (const auto& e : u.new_edges) {
      canopy_msgs::msg::CovisibilityEdge edge;
      edge.from_id(e.from_id);
      edge.to_id(e.to_id);
      edge.shared_landmarks(e.shared);
      m.covisibility().push_back(edge);
    }
    m.loop_closure(u.loop_closure);
    m.tracking_quality(1.0f);
    m.status(canopy_msgs::msg::EstimatorUpdate_Constants::STATUS_TRACKING);
    update_.publish(std::move(m));
  }

  const bool drift_;
  Context* ctx_ = nullptr;
  ReferenceEstimatorOptions options_;
  std::optional<ReferenceEstimator> estimator_;
  std::int64_t update_period_ns_ = 66'666'667;
  std::int64_t next_update_ns_ = 0;
  bool frames_bound_ = false;
  double mount_timeout_s_ = 5;
  std::optional<msgs::StaticTransforms> mounts_;
  std::optional<FrameCamera> camera_;  // of the first frame, until its mount is known
  bool camera_known_ = false;
  std::deque<std::int64_t> pending_frames_;
  static constexpr std::int64_t kTruthKept_ns = 2'000'000'000;  // frames later than this get no update
  std::deque<TruthSample> truth_;
  std::uint64_t frames_too_old_ = 0, truth_out_of_order_ = 0;
  Publisher<nav_msgs::msg::Odometry> odometry_;
  Publisher<canopy_msgs::msg::EstimatorUpdate> update_;
};

struct TruthEstimator final : ReferenceEstimatorComponent {
  TruthEstimator() : ReferenceEstimatorComponent(false) {}
};
struct DriftEstimator final : ReferenceEstimatorComponent {
  DriftEstimator() : ReferenceEstimatorComponent(true) {}
};

}  // namespace canopy::estimator

CANOPY_REGISTER_COMPONENT(
    canopy::estimator::TruthEstimator, "estimator.truth",
    "Ground truth as the estimate, with keyframes and covisibility (no images, no drift)");
CANOPY_REGISTER_COMPONENT(canopy::estimator::DriftEstimator, "estimator.drift",
                          "Ground truth plus seeded drift and simulated loop closures (no images)");
