// recorder.euroc — records a run's stereo, IMU and ground truth in EuRoC's ASL layout
//                  (<directory>/mav0/...), for dataset.euroc and other VIO systems.
//   inputs:  stereo (canopy_msgs/msg/StereoFrame, rectified mono8; intrinsics and baseline
//            from its CameraInfo), imu (sensor_msgs/msg/Imu), truth (nav_msgs/msg/Odometry,
//            optional: pose of S in W, twist in S)
//            tf_static (tf2_msgs/msg/TFMessage): camera 1's mount in S (recording starts with it)
//   The camera's mount, its rate and the IMU's noise (imu.*, the simulator's rig by
//   default) go into the sensor.yaml files.
#include <deque>
#include <memory>
#include <optional>
#include <stdexcept>

#include "canopy/component.hpp"
#include "canopy/dataset/euroc_writer.hpp"
#include "canopy/msgs/canopy_msgs/StereoFrame.hpp"
#include "canopy/msgs/eigen.hpp"
#include "canopy/msgs/image_view.hpp"
#include "canopy/msgs/nav_msgs/Odometry.hpp"
#include "canopy/msgs/sensor_msgs/Imu.hpp"
#include "canopy/msgs/stamp.hpp"
#include "canopy/msgs/stereo_frame.hpp"
#include "canopy/msgs/tf2_msgs/TFMessage.hpp"
#include "canopy/msgs/transforms.hpp"

namespace canopy::dataset {

class EurocRecorderComponent final : public Component {
 public:
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    directory_ = ctx.param("directory", "", "folder to write mav0/ into (created when missing); required");
    if (directory_.empty())
      throw std::invalid_argument("parameter directory is required: where to write mav0/");
    mount_timeout_s_ = ctx.param("mount_timeout_s", 5.0,
                                 "an error when camera 1's mount has not come on tf_static by then [s]",
                                 Bounds::range(0.01, 600));
    camera_rate_hz_ =
        ctx.param("camera.rate_hz", 15.0, "frame rate written to sensor.yaml [Hz]", Bounds::range(0.1, 1000));
    rig::ImuCalibration& imu = imu_;
    imu.rate_hz =
        ctx.param("imu.rate_hz", 200.0, "IMU rate written to sensor.yaml [Hz]", Bounds::range(1, 10000));
    imu.gyro_noise_density =
        ctx.param("imu.gyro_noise_density", 1.6968e-4, "[rad/s/√Hz]", Bounds::range(1e-9, 1));
    imu.gyro_random_walk =
        ctx.param("imu.gyro_random_walk", 1.9393e-5, "[rad/s²/√Hz]", Bounds::range(1e-12, 1));
    imu.accel_noise_density =
        ctx.param("imu.accel_noise_density", 2.0e-3, "[m/s²/√Hz]", Bounds::range(1e-9, 10));
    imu.accel_random_walk =
        ctx.param("imu.accel_random_walk", 3.0e-3, "[m/s³/√Hz]", Bounds::range(1e-12, 10));
    ctx.subscribe<canopy_msgs::msg::StereoFrame>(
        "stereo", [this](const canopy_msgs::msg::StereoFrame& f) { on_frame(f); },
        SubscribeOptions{
            .queue_depth = 8, .policy = QueuePolicy::block, .description = "rectified mono8 stereo"});
    ctx.subscribe<sensor_msgs::msg::Imu>(
        "imu", [this](const sensor_msgs::msg::Imu& m) { on_imu(m); },
        SubscribeOptions{.queue_depth = 400, .policy = QueuePolicy::block, .description = "IMU samples"});
    ctx.subscribe<nav_msgs::msg::Odometry>(
        "truth", [this](const nav_msgs::msg::Odometry& m) { on_truth(m); },
        SubscribeOptions{.queue_depth = 200,
                         .policy = QueuePolicy::block,
                         .required = false,
                         .description = "ground truth"});
    ctx.subscribe<tf2_msgs::msg::TFMessage>(
        "tf_static", [this](const tf2_msgs::msg::TFMessage& m) { mounts_->add(m); },
        SubscribeOptions{.queue_depth = 10, .policy = QueuePolicy::block, .description = "camera 1's mount"});
  }

  void start() override {
    mounts_.emplace(ctx_->input_topic("tf_static"), seconds_to_duration(mount_timeout_s_),
                    [this](const std::string& note, bool problem) {
                      problem ? ctx_->log().warn(note) : ctx_->log().info(note);
                    });
  }

  void stop() override {
    if (!writer_) {
      ctx_->log().warn("no stereo frame arrived: nothing recorded in ", directory_);
      return;
    }
    writer_->flush();
    ctx_->log().info(
        "wrote ", writer_->frames(), " stereo frames, ", writer_->imu_samples(), " IMU samples and ",
        writer_->ground_truth_states(), " ground-truth states to ", writer_->mav0(),
        early_
            ? " (" + std::to_string(early_) + " IMU and truth samples long before the first frame left out)"
            : std::string());
  }

 private:
  void on_frame(const canopy_msgs::msg::StereoFrame& f) {
    try {
      const msgs::ImageView<std::uint8_t> left(f.left(), "mono8"), right(f.right(), "mono8");
      if (!writer_ && !open(f)) return;
      if (static_cast<int>(left.width()) != camera_.width ||
          static_cast<int>(left.height()) != camera_.height || right.width() != left.width() ||
          right.height() != left.height()) {
        throw std::invalid_argument("frame size differs from the first frame's");
      }
      if (f.left().step() != f.right().step())
        throw std::invalid_argument("left and right rows differ in step");
      writer_->write_frame(msgs::from_msg(f.header().stamp()).ns, left.row(0).data(), right.row(0).data(),
                           static_cast<int>(f.left().step()));
    } catch (const std::invalid_argument& e) {
      if (log_this_occurrence(++rejected_))
        ctx_->log().warn("did not record a stereo frame: ", e.what(), " (", rejected_, " so far)");
    }
  }

  // False while camera 1's mount has not come.
  bool open(const canopy_msgs::msg::StereoFrame& f) {
    const std::string& camera = f.header().frame_id();
    const auto T_SC = mounts_->find("S", camera, msgs::from_msg(f.header().stamp()));
    if (!T_SC) return false;
    std::string error;
    const msgs::RectifiedPinhole c = msgs::rectified_pinhole(f, &error);
    if (!error.empty()) throw std::invalid_argument(error);
    camera_ = {c.width, c.height, c.fx, c.fy, c.cx, c.cy, c.baseline_m, *T_SC};
    writer_ = std::make_unique<EurocWriter>(directory_, EurocRecording{camera_, camera_rate_hz_, imu_});
    for (const auto& s : pending_imu_)
      writer_->write_imu(s.stamp_ns, s.angular_velocity, s.linear_acceleration);
    pending_imu_.clear();
    return true;
  }

  // IMU samples before the first frame are written too (static initialisation needs them).
  void on_imu(const sensor_msgs::msg::Imu& m) {
    const EurocImuSample s{msgs::from_msg(m.header().stamp()).ns, msgs::to_eigen(m.angular_velocity()),
                           msgs::to_eigen(m.linear_acceleration())};
    if (writer_) return writer_->write_imu(s.stamp_ns, s.angular_velocity, s.linear_acceleration);
    pending_imu_.push_back(s);
    if (pending_imu_.size() > kPendingImu) {  // a few seconds at 200 Hz are plenty
      pending_imu_.pop_front();
      ++early_;
    }
  }

  void on_truth(const nav_msgs::msg::Odometry& m) {
    const Eigen::Isometry3d T_WS = msgs::to_eigen(m.pose().pose());
    const Eigen::Vector3d v_W = T_WS.linear() * msgs::to_eigen(m.twist().twist().linear());
    if (!writer_) {
      ++early_;
      return;
    }
    writer_->write_ground_truth(msgs::from_msg(m.header().stamp()).ns, T_WS, v_W);
  }

  Context* ctx_ = nullptr;
  std::string directory_;
  double mount_timeout_s_ = 5;
  std::optional<msgs::StaticTransforms> mounts_;
  double camera_rate_hz_ = 15;
  rig::ImuCalibration imu_;
  rig::RectifiedStereo camera_;
  std::unique_ptr<EurocWriter> writer_;
  static constexpr std::size_t kPendingImu = 2000;
  std::deque<EurocImuSample> pending_imu_;
  std::uint64_t rejected_ = 0, early_ = 0;
};

}  // namespace canopy::dataset

CANOPY_REGISTER_COMPONENT(canopy::dataset::EurocRecorderComponent, "recorder.euroc",
                          "Records stereo, IMU and ground truth in EuRoC's ASL layout");
