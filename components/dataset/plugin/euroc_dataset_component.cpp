// dataset.euroc — plays an EuRoC ASL folder (mav0/): rectified stereo, IMU and, when the
//                 folder or a file has it, ground truth. Stamps are graph time: the
//                 dataset's time minus its first sample's (logged at start), plus the
//                 start time when following the wall clock.
//   outputs: stereo (canopy_msgs/msg/StereoFrame): rectified mono8 pair, camera 1 = cam0
//            imu (sensor_msgs/msg/Imu) in S (imu0)
//            truth (nav_msgs/msg/Odometry): ground truth, pose of S in the ground truth's
//            world, twist in S (when there is ground truth, over the sensor data's span)
//            tf_static (tf2_msgs/msg/TFMessage) once, first: the rectified C1 and C2 in S
//   Owning the clock (lockstep), it steps from sample to sample; following the graph's
//   clock, it plays in real time. The run ends after the last sample.
#include <algorithm>
#include <limits>

#include "canopy/component.hpp"
#include "canopy/dataset/euroc.hpp"
#include "canopy/msgs/canopy_msgs/StereoFrame.hpp"
#include "canopy/msgs/eigen.hpp"
#include "canopy/msgs/nav_msgs/Odometry.hpp"
#include "canopy/msgs/sensor_msgs/Imu.hpp"
#include "canopy/msgs/stamp.hpp"
#include "canopy/msgs/stereo_frame.hpp"
#include "canopy/msgs/tf2_msgs/TFMessage.hpp"
#include "canopy/msgs/transforms.hpp"

namespace canopy::dataset {

class EurocDatasetComponent final : public Component {
 public:
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    path_ = ctx.param("path", "", "the EuRoC mav0/ folder (cam0, cam1, imu0 with sensor.yaml files)");
    ground_truth_path_ = ctx.param("ground_truth", "",
                                   "ground-truth CSV (ns, p, q wxyz, v, b_w, b_a; '' = "
                                   "mav0/state_groundtruth_estimate0/data.csv when present)");
    if (path_.empty()) throw std::invalid_argument("parameter path is required: an EuRoC mav0/ folder");
    sequence_ = read_euroc(path_, ground_truth_path_);
    rectifier_ = std::make_unique<rig::StereoRectifier>(sequence_.calibration);
    stereo_ = ctx.publisher<canopy_msgs::msg::StereoFrame>("stereo", "rectified mono8 pair");
    imu_ = ctx.publisher<sensor_msgs::msg::Imu>("imu", "IMU samples in S");
    truth_ = ctx.publisher<nav_msgs::msg::Odometry>("truth", "ground truth (when the dataset has it)");
    tf_static_ = ctx.publisher<tf2_msgs::msg::TFMessage>("tf_static", "the rectified cameras' mounts in S");
    if (ctx.owns_clock()) {
      ctx.drive_clock([this](Time now) { return step(now); });
    } else {
      ctx.timer("follow clock", std::chrono::milliseconds(2), [this] { follow_clock(); });
    }
  }

  void start() override {
    origin_ns_ = std::numeric_limits<std::int64_t>::max();
    if (!sequence_.imu.empty()) origin_ns_ = sequence_.imu.front().stamp_ns;
    if (!sequence_.frames.empty()) origin_ns_ = std::min(origin_ns_, sequence_.frames.front().stamp_ns);
    if (origin_ns_ == std::numeric_limits<std::int64_t>::max()) origin_ns_ = 0;
    // Ground truth only over the sensor data (a whole sequence's file outlasts a slice).
    std::int64_t end_ns = origin_ns_;
    if (!sequence_.imu.empty()) end_ns = std::max(end_ns, sequence_.imu.back().stamp_ns);
    if (!sequence_.frames.empty()) end_ns = std::max(end_ns, sequence_.frames.back().stamp_ns);
    const std::size_t all_truth = sequence_.ground_truth.size();
    std::erase_if(sequence_.ground_truth,
                  [&](const EurocGroundTruth& g) { return g.stamp_ns < origin_ns_ || g.stamp_ns > end_ns; });
    if (sequence_.ground_truth.size() < all_truth)
      ctx_->log().info("ground truth: ", all_truth - sequence_.ground_truth.size(),
                       " states outside the sensor data left out");
    const auto& r = rectifier_->rectified();
    ctx_->log().info(sequence_.frames.size(), " stereo frames (", sequence_.unpaired_frames,
                     " unpaired skipped), ", sequence_.imu.size(), " IMU samples, ",
                     sequence_.ground_truth.size(), " ground-truth states; time 0 = dataset time ",
                     origin_ns_, " ns; rectified ", r.width, "×", r.height, ", f ", r.fx, " px, baseline ",
                     r.baseline_m, " m");
    started_at_ = ctx_->now();
    // Following the graph's clock, playback starts now: stamps are graph time.
    stamp_offset_ns_ = ctx_->owns_clock() ? 0 : started_at_.ns;
  }

 private:
  // Graph time of the next sample of any stream, or nullopt at the end.
  std::optional<std::int64_t> next_event() const {
    std::optional<std::int64_t> t;
    auto consider = [&](std::int64_t stamp) {
      t = t ? std::min(*t, stamp - origin_ns_) : stamp - origin_ns_;
    };
    if (next_imu_ < sequence_.imu.size()) consider(sequence_.imu[next_imu_].stamp_ns);
    if (next_frame_ < sequence_.frames.size()) consider(sequence_.frames[next_frame_].stamp_ns);
    if (next_truth_ < sequence_.ground_truth.size()) consider(sequence_.ground_truth[next_truth_].stamp_ns);
    return t;
  }

  Time step(Time now) {
    publish_until(now.ns);
    const auto next = next_event();
    if (!next) {
      ctx_->request_stop("dataset played to the end");
      return Time{now.ns + 1'000'000};
    }
    return Time{std::max(*next, now.ns + 1)};
  }

  void follow_clock() {
    publish_until((ctx_->now() - started_at_).count());
    if (!next_event() && !ended_) {
      ended_ = true;
      ctx_->request_stop("dataset played to the end");
    }
  }

  // Everything up to graph time t, in time order; IMU before a frame of the same time.
  void publish_until(std::int64_t t) {
    if (!mounts_sent_) {
      const auto& r = rectifier_->rectified();
      tf_static_.publish(msgs::tf_message(
          {{"S", "C1", r.T_SC1}, {"S", "C2", r.T_SC1 * Eigen::Translation3d(r.baseline_m, 0, 0)}},
          Time{stamp_offset_ns_}));
      mounts_sent_ = true;
    }
    for (;;) {
      const std::int64_t imu = next_imu_ < sequence_.imu.size()
                                   ? sequence_.imu[next_imu_].stamp_ns - origin_ns_
                                   : std::numeric_limits<std::int64_t>::max();
      const std::int64_t frame = next_frame_ < sequence_.frames.size()
                                     ? sequence_.frames[next_frame_].stamp_ns - origin_ns_
                                     : std::numeric_limits<std::int64_t>::max();
      const std::int64_t truth = next_truth_ < sequence_.ground_truth.size()
                                     ? sequence_.ground_truth[next_truth_].stamp_ns - origin_ns_
                                     : std::numeric_limits<std::int64_t>::max();
      const std::int64_t first = std::min({imu, frame, truth});
      if (first > t || first == std::numeric_limits<std::int64_t>::max()) return;
      if (imu == first) {
        publish_imu(sequence_.imu[next_imu_++]);
      } else if (truth == first) {
        publish_truth(sequence_.ground_truth[next_truth_++]);
      } else {
        publish_frame(sequence_.frames[next_frame_++]);
      }
    }
  }

  void publish_imu(const EurocImuSample& s) {
    sensor_msgs::msg::Imu m;
    m.header().stamp(msgs::to_msg(Time{s.stamp_ns - origin_ns_ + stamp_offset_ns_}));
    m.header().frame_id("S");
    m.orientation().w(1);
    m.orientation_covariance()[0] = -1;  // ROS: no orientation estimate
    m.angular_velocity(msgs::to_vector3(s.angular_velocity));
    m.linear_acceleration(msgs::to_vector3(s.linear_acceleration));
    imu_.publish(std::move(m));
  }

  void publish_truth(const EurocGroundTruth& g) {
    nav_msgs::msg::Odometry m;
    m.header().stamp(msgs::to_msg(Time{g.stamp_ns - origin_ns_ + stamp_offset_ns_}));
    m.header().frame_id("W_gt");
    m.child_frame_id("S");
    m.pose().pose().position(msgs::to_point(g.position));
    m.pose().pose().orientation(msgs::to_quaternion(g.orientation));
    m.twist().twist().linear(msgs::to_vector3(g.orientation.conjugate() * g.velocity));  // ROS: in S
    truth_.publish(std::move(m));
  }

  void publish_frame(const EurocFrame& f) {
    const auto& r = rectifier_->rectified();
    const Time stamp{f.stamp_ns - origin_ns_ + stamp_offset_ns_};
    std::vector<std::uint8_t> raw_left, raw_right;
    try {
      raw_left = load_mono8(f.left_path, r.width, r.height);
      raw_right = load_mono8(f.right_path, r.width, r.height);
    } catch (const std::runtime_error& e) {
      ctx_->log().warn("skipped the frame of ", to_string(stamp), ": ", e.what());
      return;
    }
    std::vector<std::uint8_t> left(raw_left.size()), right(raw_right.size());
    rectifier_->rectify(raw_left.data(), raw_right.data(), left.data(), right.data());
    auto m = msgs::stereo_frame(std::move(left), std::move(right),
                                {r.width, r.height, r.fx, r.fy, r.cx, r.cy, r.baseline_m}, stamp);
    stereo_.publish(std::move(m));
  }

  Context* ctx_ = nullptr;
  std::string path_, ground_truth_path_;
  EurocSequence sequence_;
  std::unique_ptr<rig::StereoRectifier> rectifier_;
  std::int64_t origin_ns_ = 0, stamp_offset_ns_ = 0;
  Time started_at_{};
  std::size_t next_imu_ = 0, next_frame_ = 0, next_truth_ = 0;
  bool ended_ = false;
  Publisher<canopy_msgs::msg::StereoFrame> stereo_;
  Publisher<sensor_msgs::msg::Imu> imu_;
  Publisher<nav_msgs::msg::Odometry> truth_;
  Publisher<tf2_msgs::msg::TFMessage> tf_static_;
  bool mounts_sent_ = false;
};

}  // namespace canopy::dataset

CANOPY_REGISTER_COMPONENT(canopy::dataset::EurocDatasetComponent, "dataset.euroc",
                          "Plays an EuRoC ASL folder: rectified stereo, IMU and ground truth");
