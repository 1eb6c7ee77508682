// estimator.vislam — stereo visual-inertial odometry (OKVIS2-like sliding window; see
//                    canopy/estimator/vio/visual_inertial_odometry.hpp). mode: vio, or
//                    slam: the same with loop closures (canopy/estimator/slam/slam_backend.hpp)
//                    that move the window and the past keyframes, and the keyframes' pose
//                    graph optimised in the background after each loop (merged at the
//                    frame after its solve, so lockstep runs stay repeatable).
//   inputs:  stereo (canopy_msgs/msg/StereoFrame, rectified mono8; intrinsics and baseline
//            from its CameraInfo P matrices), imu (sensor_msgs/msg/Imu, in S)
//            tf_static (tf2_msgs/msg/TFMessage): camera 1's mount in S (frames wait for it)
//   outputs: odometry (nav_msgs/msg/Odometry) per IMU sample: the latest optimised state
//            propagated with the IMU (pose of S in W, twist in S)
//            update (canopy_msgs/msg/EstimatorUpdate) per frame: latest and changed states,
//            keyframe flags, covisibility, tracking quality and status; with a loop
//            closure, loop_closure set, every moved state and the loop edge; the frame
//            that merges a background solve carries every state the merge moved
//   The IMU noise densities are parameters, or come from an EuRoC calibration folder
//   (calibration.euroc: mav0/).
#include <cmath>
#include <deque>
#include <memory>
#include <optional>
#include <stdexcept>

#include "canopy/component.hpp"
#include "canopy/estimator/slam/slam_backend.hpp"
#include "canopy/estimator/vio/so3.hpp"
#include "canopy/estimator/vio/visual_inertial_odometry.hpp"
#include "canopy/msgs/canopy_msgs/EstimatorUpdate.hpp"
#include "canopy/msgs/canopy_msgs/StereoFrame.hpp"
#include "canopy/msgs/eigen.hpp"
#include "canopy/msgs/image_view.hpp"
#include "canopy/msgs/nav_msgs/Odometry.hpp"
#include "canopy/msgs/sensor_msgs/Imu.hpp"
#include "canopy/msgs/stamp.hpp"
#include "canopy/msgs/stereo_frame.hpp"
#include "canopy/msgs/tf2_msgs/TFMessage.hpp"
#include "canopy/msgs/transforms.hpp"
#include "canopy/rig/euroc_calibration.hpp"

namespace canopy::estimator {

namespace {

using namespace canopy::estimator::vio;

canopy_msgs::msg::StateEstimate state_message(const VioState& s) {
  canopy_msgs::msg::StateEstimate m;
  m.id(s.id);
  m.stamp(msgs::to_msg(Time{s.stamp_ns}));
  m.pose(msgs::to_pose(s.T_WS));
  m.velocity(msgs::to_vector3(s.velocity_W));
  m.gyro_bias(msgs::to_vector3(s.gyro_bias));
  m.accel_bias(msgs::to_vector3(s.accel_bias));
  m.keyframe(s.keyframe);
  return m;
}

std::uint8_t status_constant(TrackingStatus status) {
  namespace constants = canopy_msgs::msg::EstimatorUpdate_Constants;
  switch (status) {
    case TrackingStatus::kInitialising:
      return constants::STATUS_INITIALISING;
    case TrackingStatus::kTracking:
      return constants::STATUS_TRACKING;
    case TrackingStatus::kLost:
      return constants::STATUS_LOST;
  }
  return constants::STATUS_LOST;
}

}  // namespace

class VislamComponent final : public Component {
 public:
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    slam_mode_ = ctx.param("mode", "vio", "vio: odometry without loop closure; slam: with loop closures",
                           Bounds::one_of({"vio", "slam"})) == "slam";
    vocabulary_path_ = ctx.param("loop.vocabulary", std::string(CANOPY_DEFAULT_VOCABULARY),
                                 "bag-of-words vocabulary file of mode slam (canopy-vocab)");
    ctx.params(loop_options_, "loop.");
    optimise_in_background_ = ctx.param("loop.optimise_in_background", true,
                                        "mode slam: optimise the keyframes' pose graph after each loop");
    ctx.params(pose_graph_options_, "loop.pose_graph.");
    VioOptions& o = options_;
    const std::string euroc = ctx.param(
        "calibration.euroc", "", "EuRoC mav0/ folder: IMU noise from its imu0/sensor.yaml ('' = imu.*)");
    mount_timeout_s_ = ctx.param("mount_timeout_s", 5.0,
                                 "an error when camera 1's mount has not come on tf_static by then [s]",
                                 Bounds::range(0.01, 600));
    ctx.params(o);
    ctx.params(o.imu, "imu.");
    if (!euroc.empty()) {
      const rig::EurocCalibration calibration = rig::read_euroc_calibration(euroc);
      o.imu = {calibration.imu.gyro_noise_density, calibration.imu.gyro_random_walk,
               calibration.imu.accel_noise_density, calibration.imu.accel_random_walk};
    }

    std::string error;
    if (!o.SettingsValid(&error)) throw std::invalid_argument("estimator settings: " + error);
    if (!pose_graph_options_.IsValid(&error)) throw std::invalid_argument("loop.pose_graph: " + error);
    odometry_ =
        ctx.publisher<nav_msgs::msg::Odometry>("odometry", "latest estimate propagated to each IMU sample");
    update_ = ctx.publisher<canopy_msgs::msg::EstimatorUpdate>("update",
                                                               "states changed by each frame's optimisation");
    ctx.subscribe<sensor_msgs::msg::Imu>(
        "imu", [this](const sensor_msgs::msg::Imu& m) { on_imu(m); },
        SubscribeOptions{
            .queue_depth = 400, .policy = QueuePolicy::block, .description = "IMU samples in S"});
    ctx.subscribe<canopy_msgs::msg::StereoFrame>(
        "stereo", [this](const std::shared_ptr<const canopy_msgs::msg::StereoFrame>& f) { on_frame(f); },
        SubscribeOptions{
            .queue_depth = 4, .policy = QueuePolicy::block, .description = "rectified mono8 stereo"});
    ctx.subscribe<tf2_msgs::msg::TFMessage>(
        "tf_static", [this](const tf2_msgs::msg::TFMessage& m) { mounts_->add(m); },
        SubscribeOptions{.queue_depth = 10, .policy = QueuePolicy::block, .description = "camera 1's mount"});
    // Last, so that a missing vocabulary is the one error reported.
    if (slam_mode_) vocabulary_.emplace(slam::Vocabulary::load(vocabulary_path_));
  }

  void start() override {
    mounts_.emplace(ctx_->input_topic("tf_static"), seconds_to_duration(mount_timeout_s_),
                    [this](const std::string& note, bool problem) {
                      problem ? ctx_->log().warn(note) : ctx_->log().info(note);
                    });
  }

  void stop() override {
    if (!vio_) {
      ctx_->log().warn("no frame was processed: the estimator never started (", frames_rejected_,
                       " frames rejected)");
      return;
    }
    if (slam_) {
      const slam::LoopCloserCounters& l = slam_->loop_closer().counters();
      ctx_->log().info("loop closing: ", l.queries, " keyframes queried, ", l.candidates, " candidates, ",
                       l.verified, " verified, ", l.accepted, " loops closed, ", l.refused_by_budget,
                       " refused by the drift budget");
    }
    const VioCounters& c = vio_->counters();
    ctx_->log().info(
        c.frames, " frames, ", c.keyframes, " keyframes, ", c.lost_frames, " lost, ", c.recoveries,
        " recoveries, ", c.rejected_consensus, " RANSAC poses overruled by the IMU; IMU: ", c.imu_samples,
        " samples, ", c.imu_non_finite, " non-finite, ", c.imu_out_of_order, " out of order, ", c.imu_gaps,
        " gaps; frames: ", c.frames_out_of_order, " out of order, ", c.frames_before_initialisation,
        " before initialisation, ", c.frames_without_imu, " without IMU, ", frames_rejected_, " rejected, ",
        frames_superseded_, " processed before their IMU", c.moving_initialisation ? "; moving start" : "");
  }

 private:
  void on_imu(const sensor_msgs::msg::Imu& m) {
    const ImuMeasurement sample{msgs::from_msg(m.header().stamp()).ns, msgs::to_eigen(m.angular_velocity()),
                                msgs::to_eigen(m.linear_acceleration())};
    if (!vio_) {
      early_imu_.push_back(sample);  // kept for the static initialisation at the first frame
      while (early_imu_.size() > 2000) early_imu_.pop_front();
      return;
    }
    if (!vio_->add_imu(sample)) {
      const auto& c = vio_->counters();
      const auto bad = c.imu_non_finite + c.imu_out_of_order;
      if (log_this_occurrence(bad))
        ctx_->log().warn("ignored an IMU sample of ", to_string(Time{sample.stamp_ns}), " (",
                         c.imu_non_finite, " non-finite, ", c.imu_out_of_order, " out of order so far)");
      return;
    }
    if (pending_ && vio_->imu_covers(msgs::from_msg(pending_->header().stamp()).ns))
      process(std::move(pending_));
    if (const auto state = vio_->propagated())
      publish_odometry(*state, sample.angular_velocity - state->gyro_bias);
  }

  void on_frame(const std::shared_ptr<const canopy_msgs::msg::StereoFrame>& frame) {
    if (!vio_ && !create_estimator(*frame)) return;
    // A frame waits for the IMU samples up to its time; a newer frame takes its turn.
    if (pending_) {
      ++frames_superseded_;
      process(std::move(pending_));
    }
    if (vio_->imu_covers(msgs::from_msg(frame->header().stamp()).ns)) {
      process(frame);
    } else {
      pending_ = frame;
    }
  }

  bool create_estimator(const canopy_msgs::msg::StereoFrame& frame) {
    const std::string& camera = frame.header().frame_id();
    const auto T_SC = mounts_->find("S", camera, msgs::from_msg(frame.header().stamp()));
    if (!T_SC) return false;
    options_.T_SC = *T_SC;
    std::string error;
    const msgs::RectifiedPinhole c = msgs::rectified_pinhole(frame, &error);
    options_.camera = {c.fx, c.fy, c.cx, c.cy, c.baseline_m, c.width, c.height};
    if (error.empty() && !options_.IsValid(&error)) error = "stereo frame's camera: " + error;
    if (!error.empty()) {
      reject(error);
      return false;
    }
    vio_ = std::make_unique<VisualInertialOdometry>(options_);
    if (vocabulary_) slam_.emplace(loop_options_, std::move(*vocabulary_), options_.camera, options_.T_SC);
    for (const auto& s : early_imu_) vio_->add_imu(s);
    early_imu_.clear();
    ctx_->log().info("camera ", options_.camera.width, "×", options_.camera.height, ", f ",
                     options_.camera.fx, " px, baseline ", options_.camera.baseline_m, " m");
    return true;
  }

  void process(std::shared_ptr<const canopy_msgs::msg::StereoFrame> frame) {
    const std::int64_t stamp = msgs::from_msg(frame->header().stamp()).ns;
    std::optional<msgs::ImageView<std::uint8_t>> left, right;
    try {
      left.emplace(frame->left(), "mono8");
      right.emplace(frame->right(), "mono8");
    } catch (const std::invalid_argument& e) {
      reject(std::string("stereo frame: ") + e.what());
      return;
    }
    const auto& cam = options_.camera;
    if (static_cast<int>(left->width()) != cam.width || static_cast<int>(left->height()) != cam.height ||
        left->width() != right->width() || left->height() != right->height()) {
      reject("stereo frame of " + std::to_string(left->width()) + "×" + std::to_string(left->height()) +
             " / " + std::to_string(right->width()) + "×" + std::to_string(right->height()) +
             ", the first was " + std::to_string(cam.width) + "×" + std::to_string(cam.height));
      return;
    }
    const auto step = [](const msgs::ImageView<std::uint8_t>& v) {
      return v.height() > 1 ? static_cast<int>(v.row(1).data() - v.row(0).data())
                            : static_cast<int>(v.width());
    };
    const GrayImage l{cam.width, cam.height, step(*left), left->row(0).data()};
    const GrayImage r{cam.width, cam.height, step(*right), right->row(0).data()};
    auto update = vio_->add_frame(stamp, l, r);
    if (!update) return;
    std::optional<slam::LoopClosure> loop;
    if (slam_) {
      std::optional<slam::LoopClosingTimings> timings;
      loop = slam_->process(*vio_, *update, &timings);
      if (timings) {
        ctx_->record_stage_time("place recognition", timings->recognition_ms * 1e-3);
        ctx_->record_stage_time("loop verification", timings->verification_ms * 1e-3);
        if (loop) ctx_->record_stage_time("loop correction", timings->correction_ms * 1e-3);
      }
      if (loop) log_loop(*loop);
      if (solved_) merge_background_solve(*update);
      if (optimise_in_background_ && !solving_) start_background_solve();
    }
    ctx_->record_stage_time("keypoint detection", update->timings.detect_ms * 1e-3);
    ctx_->record_stage_time("matching", update->timings.match_ms * 1e-3);
    ctx_->record_stage_time("optimisation", update->timings.optimise_ms * 1e-3);
    if (update->status == TrackingStatus::kLost && !was_lost_) {
      ctx_->log().warn("tracking lost at ", to_string(Time{stamp}), ": ", update->tracked, " of ",
                       update->keypoints, " keypoints matched; propagating with the IMU");
    } else if (update->status == TrackingStatus::kTracking && was_lost_) {
      ctx_->log().info("tracking recovered at ", to_string(Time{stamp}), ": ", update->tracked, " matches");
    }
    was_lost_ = update->status == TrackingStatus::kLost;
    publish_update(*update, stamp, loop && loop->accepted());
  }

  void log_loop(const slam::LoopClosure& loop) {
    if (!loop.accepted()) {
      ctx_->log().warn("loop from keyframe ", loop.current, " to ", loop.revisited,
                       " refused: ", loop.correction.refusal);
      return;
    }
    // The measured motion (the current body in the revisited one) lets an evaluation
    // tell a true loop from a false one against the ground truth.
    const Eigen::Vector3d& p = loop.T_SrevisitedScurrent.translation();
    ctx_->log().info("loop closed from keyframe ", loop.current, " (t ", loop.current_t_s, " s) to ",
                     loop.revisited, " (t ", loop.revisited_t_s, " s), measured motion [", p.x(), " ", p.y(),
                     " ", p.z(), "] m, yaw ", vio::yaw_of(loop.T_SrevisitedScurrent.linear()) * 180 / M_PI,
                     " deg: ", loop.verification.inliers, " of ", loop.verification.matches,
                     " matched landmarks agree (yaw to ", loop.verification.yaw_sigma_rad * 180 / M_PI,
                     " deg, position to ", loop.verification.position_sigma_m, " m), corrected ",
                     loop.correction.position_error_m, " m and ", loop.correction.rotation_error_deg,
                     " deg after ", loop.correction.distance_m, " m, ", loop.moved.size(),
                     " keyframes moved");
  }

  void start_background_solve() {
    auto solve = slam_->take_pose_graph();
    if (!solve) return;
    solving_ = true;
    auto shared = std::make_shared<const slam::BackgroundSolve>(std::move(*solve));
    ctx_->run_in_background(
        "pose graph",
        [shared, options = pose_graph_options_] { return slam::optimise_pose_graph(shared->graph, options); },
        [this, shared](slam::PoseGraphSolution solution) {
          solving_ = false;
          solved_.emplace(shared, std::move(solution));
        });
  }

  // At the frame after the solve: a fixed point in the frame sequence whatever the
  // solve's wall time in lockstep (the clock waits for background jobs).
  void merge_background_solve(VioUpdate& update) {
    const auto [solve, solution] = std::move(*solved_);
    solved_.reset();
    const slam::MergeReport merge = slam_->merge(*solve, solution, *vio_, update);
    if (!merge.merged) {
      ctx_->log().warn("background pose graph of ", solve->graph.nodes.size(), " keyframes and ",
                       solve->loops, " loops not merged: ", merge.why_not);
      return;
    }
    ctx_->log().info("background pose graph of ", solve->graph.nodes.size(), " keyframes and ", solve->loops,
                     " loops merged: ", solution.iterations, " iterations, cost ", solution.initial_cost,
                     " -> ", solution.final_cost, ", worst loop chi2 ", solution.worst_loop_chi2,
                     "; the window moved ", merge.newest_moved_m, " m and ", merge.newest_turned_deg,
                     " deg, ", merge.moved, " states moved");
  }

  void reject(const std::string& why) {
    if (log_this_occurrence(++frames_rejected_))
      ctx_->log().warn("dropped a ", why, " (", frames_rejected_, " frames dropped so far)");
  }

  void publish_update(const VioUpdate& u, std::int64_t stamp, bool loop_closure) {
    canopy_msgs::msg::EstimatorUpdate m;
    m.header().stamp(msgs::to_msg(Time{stamp}));
    m.header().frame_id("W");
    m.latest(state_message(u.latest));
    for (const auto& s : u.changed) m.changed_states().push_back(state_message(s));
    for (const auto& e : u.covisibility) {
      canopy_msgs::msg::CovisibilityEdge edge;
      edge.from_id(e.from_id);
      edge.to_id(e.to_id);
      edge.shared_landmarks(e.shared_landmarks);
      m.covisibility().push_back(edge);
    }
    m.loop_closure(loop_closure);
    m.tracking_quality(u.tracking_quality);
    m.status(status_constant(u.status));
    update_.publish(std::move(m));
  }

  void publish_odometry(const VioState& s, const Eigen::Vector3d& body_rate) {
    nav_msgs::msg::Odometry m;
    m.header().stamp(msgs::to_msg(Time{s.stamp_ns}));
    m.header().frame_id("W");
    m.child_frame_id("S");
    m.pose().pose(msgs::to_pose(s.T_WS));
    m.twist().twist().linear(msgs::to_vector3(s.T_WS.linear().transpose() * s.velocity_W));  // ROS: in S
    m.twist().twist().angular(msgs::to_vector3(body_rate));
    odometry_.publish(std::move(m));
  }

  Context* ctx_ = nullptr;
  VioOptions options_;
  std::unique_ptr<VisualInertialOdometry> vio_;
  bool slam_mode_ = false;
  std::string vocabulary_path_;
  slam::LoopCloserOptions loop_options_;
  std::optional<slam::Vocabulary> vocabulary_;  // until the estimator starts
  std::optional<slam::SlamBackend> slam_;
  bool optimise_in_background_ = true;
  slam::PoseGraphOptions pose_graph_options_;
  bool solving_ = false;  // a background solve is under way
  std::optional<std::pair<std::shared_ptr<const slam::BackgroundSolve>, slam::PoseGraphSolution>> solved_;
  double mount_timeout_s_ = 5;
  std::optional<msgs::StaticTransforms> mounts_;
  std::deque<ImuMeasurement> early_imu_;
  std::shared_ptr<const canopy_msgs::msg::StereoFrame> pending_;
  std::uint64_t frames_rejected_ = 0, frames_superseded_ = 0;
  bool was_lost_ = false;
  Publisher<nav_msgs::msg::Odometry> odometry_;
  Publisher<canopy_msgs::msg::EstimatorUpdate> update_;
};

}  // namespace canopy::estimator

CANOPY_REGISTER_COMPONENT(
    canopy::estimator::VislamComponent, "estimator.vislam",
    "Stereo visual-inertial odometry: ORB + stereo, IMU preintegration, Ceres sliding window");
