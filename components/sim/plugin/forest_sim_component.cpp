// sim.forest — the simulated forest, quadrotor and sensors that close the loop.
//   inputs:  command (canopy_msgs/msg/AttitudeThrust, optional; hovers until the first one,
//            brakes to a hover when they stop for command_timeout_s)
//   outputs: stereo (canopy_msgs/msg/StereoFrame) at the rig's camera rate, rectified mono8 pair
//            imu (sensor_msgs/msg/Imu) at the rig's IMU rate, in S
//            truth (nav_msgs/msg/Odometry) at truth_rate_hz: pose of S in W, twist in S
//            depth (canopy_msgs/msg/DepthFrame: 32FC1 metres, +Inf = nothing in range) of camera 1,
//                  per frame
//            tf_static (tf2_msgs/msg/TFMessage) once, at the start: the mounts of C1 and C2 in S
//            status (canopy_msgs/msg/SimStatus) at 10 Hz and on every new contact
//            clock (rosgraph_msgs/msg/Clock) at every step
//            trees (visualization_msgs/msg/MarkerArray) once, at the start
// The camera, its mount, the IMU's rate and noise and the body's radius come from the
// rig file (parameter rig). Frames are rendered only while someone subscribes to stereo or depth.
// With owns_clock: true it drives the sim clock (lockstep: bit-for-bit repeatable);
// otherwise it follows the graph's clock from a timer.
#include <cmath>
#include <filesystem>
#include <fstream>

#include "canopy/component.hpp"
#include "canopy/msgs/canopy_msgs/AttitudeThrust.hpp"
#include "canopy/msgs/canopy_msgs/DepthFrame.hpp"
#include "canopy/msgs/canopy_msgs/SimStatus.hpp"
#include "canopy/msgs/canopy_msgs/StereoFrame.hpp"
#include "canopy/msgs/eigen.hpp"
#include "canopy/msgs/nav_msgs/Odometry.hpp"
#include "canopy/msgs/rosgraph_msgs/Clock.hpp"
#include "canopy/msgs/sensor_msgs/Imu.hpp"
#include "canopy/msgs/stamp.hpp"
#include "canopy/msgs/tf2_msgs/TFMessage.hpp"
#include "canopy/msgs/visualization_msgs/MarkerArray.hpp"
#include "canopy/rig/rig_file.hpp"
#include "canopy/sim/simulator.hpp"
#include "sim_messages.hpp"

namespace canopy::sim {

class ForestSimComponent final : public Component {
 public:
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    SimulatorOptions& o = options_;
    ctx.params(o.forest, "forest.");
    o.start_position.x() = ctx.param("start.x", 0.0, "start position x in W [m]");
    o.start_position.y() = ctx.param("start.y", 0.0, "start position y in W [m]");
    o.start_position.z() =
        ctx.param("start.z", 1.5, "start height [m] (the drone starts hovering)", Bounds::range(0.3, 100));
    o.start_yaw_rad =
        ctx.param("start.yaw_deg", 0.0, "start heading [deg]", Bounds::range(-360, 360)) * M_PI / 180;
    o.forest.start_x_m = o.start_position.x();
    o.forest.start_y_m = o.start_position.y();
    rig_file_ = ctx.param("rig", "",
                          "the vehicle's rig file: camera, mounts, IMU noise, body radius (e.g. "
                          "configs/rigs/forest_stereo.yaml)");
    o.render.pixel_noise_stddev =
        ctx.param("camera.pixel_noise", 0.0, "Gaussian pixel noise [grey levels]", Bounds::range(0, 50));
    o.render.max_range_m =
        ctx.param("camera.max_range_m", 60.0, "farthest rendered surface [m]", Bounds::range(1, 1000));
    o.render.threads =
        ctx.param("camera.render_threads", 2,
                  "threads rendering a stereo pair (2: the right view beside the left; the same "
                  "images either way)",
                  Bounds::range(1, 2));
    o.imu.extra_gyro_noise_density =
        ctx.param("imu.extra_gyro_noise_density", 0.0, "unmodelled extra gyroscope noise [rad/s/sqrt(Hz)]",
                  Bounds::at_least(0));
    o.imu.extra_accel_noise_density =
        ctx.param("imu.extra_accel_noise_density", 0.0,
                  "unmodelled extra accelerometer noise [m/s^2/sqrt(Hz)]", Bounds::at_least(0));
    ctx.params(o.vehicle, "vehicle.");
    o.physics_rate_hz =
        ctx.param("physics_rate_hz", 1000.0, "integration rate [Hz]", Bounds::range(500, 20000));
    o.truth_rate_hz = ctx.param("truth_rate_hz", 100.0, "ground-truth rate [Hz]", Bounds::range(1, 2000));
    o.command_timeout_s = ctx.param("command_timeout_s", o.command_timeout_s,
                                    "without a command this long the flight controller brakes to a hover "
                                    "(PX4's offboard-loss failsafe) [s] (0: keep the last command)",
                                    Bounds::range(0, 60));
    o.seed = static_cast<std::uint64_t>(
        ctx.param<std::int64_t>("seed", 1, "seed of IMU and pixel noise", Bounds::at_least(0)));
    o.render.texture_seed = o.forest.seed;
    duration_s_ =
        ctx.param("duration_s", 0.0, "end the run after this much sim time (0 = never)", Bounds::at_least(0));
    stop_on_collision_ = ctx.param("stop_on_collision", false, "end the run at the first contact");
    export_dir_ = ctx.param("export_dir", "", "write trees.csv and world.ply here at start ('' = don't)");

    stereo_ = ctx.publisher<canopy_msgs::msg::StereoFrame>("stereo", "rectified stereo pair");
    imu_ = ctx.publisher<sensor_msgs::msg::Imu>("imu", "IMU in S");
    truth_ = ctx.publisher<nav_msgs::msg::Odometry>("truth", "ground truth: pose of S in W, twist in S");
    depth_ = ctx.publisher<canopy_msgs::msg::DepthFrame>("depth", "ground-truth depth of camera 1 (32FC1)");
    tf_static_ = ctx.publisher<tf2_msgs::msg::TFMessage>("tf_static", "the rig's mounts: C1, C2 in S, once");
    status_ = ctx.publisher<canopy_msgs::msg::SimStatus>("status", "collisions");
    clock_ = ctx.publisher<rosgraph_msgs::msg::Clock>("clock", "sim time");
    trees_ = ctx.publisher<visualization_msgs::msg::MarkerArray>("trees", "trunks as cylinder markers");
    ctx.subscribe<canopy_msgs::msg::AttitudeThrust>(
        "command", [this](const canopy_msgs::msg::AttitudeThrust& c) { on_command(c); },
        SubscribeOptions{
            .queue_depth = 4, .required = false, .description = "attitude and thrust for the inner loop"});
    if (ctx.owns_clock()) {
      ctx.drive_clock([this](Time now) { return step(now); });
    } else {
      // Follow the graph's clock: emit every event whose time has passed.
      ctx.timer("follow clock", std::chrono::milliseconds(5), [this] { follow_clock(); });
    }
    // Last, so that everything above is declared when there is no rig (canopy components).
    if (rig_file_.empty())
      throw std::invalid_argument(
          "parameter rig is required: a rig file such as configs/rigs/forest_stereo.yaml");
    apply_rig(rig::read_rig_file(rig_file_));
  }

  void start() override {
    simulator_ = std::make_unique<Simulator>(options_);
    if (!export_dir_.empty()) export_world();
    started_at_ = ctx_->now();
    // Following the graph's clock, the simulation's time 0 is the start: stamps are graph time.
    stamp_offset_ns_ = ctx_->owns_clock() ? 0 : started_at_.ns;
  }

 private:
  Time step(Time now) {
    const SimulatorEvents events = simulator_->advance_to(now.ns);
    publish(events);
    if (duration_s_ > 0 && now.seconds() >= duration_s_)
      ctx_->request_stop("simulated " + std::to_string(duration_s_) + " s");
    return Time{simulator_->next_event_ns()};
  }

  void follow_clock() {
    const std::int64_t elapsed = (ctx_->now() - started_at_).count();
    while (simulator_->next_event_ns() <= elapsed)
      publish(simulator_->advance_to(simulator_->next_event_ns()));
    if (duration_s_ > 0 && elapsed * 1e-9 >= duration_s_)
      ctx_->request_stop("simulated " + std::to_string(duration_s_) + " s");
  }

  void on_command(const canopy_msgs::msg::AttitudeThrust& c) {
    const Eigen::Quaterniond q = msgs::to_eigen(c.attitude());
    if (!std::isfinite(c.thrust()) || !q.coeffs().allFinite() || q.norm() < 1e-6) {
      ctx_->log().warn("ignored an AttitudeThrust command with a non-finite or zero quaternion/thrust");
      return;
    }
    simulator_->set_command({q.normalized(), c.thrust()});
  }

  void publish(const SimulatorEvents& e) {
    const Time stamp{stamp_offset_ns_ + e.time_ns};
    if (!trees_sent_) {
      tf_static_.publish(rig_transforms(options_.camera, stamp));
      trees_.publish(tree_markers(simulator_->world().forest(), stamp));
      trees_sent_ = true;
    }
    clock_.publish(clock_message(stamp));
    if (e.imu) imu_.publish(imu_message(*e.imu, options_.imu, options_.imu_rate_hz, stamp));
    if (e.truth) truth_.publish(odometry_message(*e.truth, stamp));
    if (e.new_contact || e.time_ns % 100'000'000 == 0) status_.publish(status_message(*simulator_, stamp));
    if (e.failsafe_began)
      ctx_->log().warn("no command for ", options_.command_timeout_s,
                       " s: the flight controller brakes to a hover until commands come again");
    if (e.new_contact) {
      ctx_->log().warn("contact with ", e.new_contact->with, " at (", e.new_contact->position.transpose(),
                       ")");
      if (stop_on_collision_) ctx_->request_stop("contact with " + e.new_contact->with);
    }
    if (e.camera_pose && (stereo_.has_subscribers() || depth_.has_subscribers())) {
      // Rendering takes longer than a step: do it beside the rest of the graph.
      ctx_->run_in_background(
          "render",
          [world = simulator_->shared_world(), rig = options_.camera, render = options_.render,
           pose = *e.camera_pose, frame = e.camera_frame, seed = options_.seed] {
            return render_stereo(*world, rig, pose, render, seed * 1'000'003 + frame);
          },
          [this, stamp](StereoImages images) {
            depth_.publish(depth_message(images, options_.camera, options_.render.max_range_m, stamp));
            stereo_.publish(stereo_message(std::move(images), options_.camera, stamp));
          });
    }
  }

  void apply_rig(const rig::Rig& rig) {
    SimulatorOptions& o = options_;
    o.camera = StereoRig::from(rig.stereo);
    o.camera_rate_hz = rig.stereo.rate_hz;
    o.imu_rate_hz = rig.imu.rate_hz;
    o.imu.gyro_noise_density = rig.imu.gyro_noise_density;
    o.imu.gyro_random_walk = rig.imu.gyro_random_walk;
    o.imu.accel_noise_density = rig.imu.accel_noise_density;
    o.imu.accel_random_walk = rig.imu.accel_random_walk;
    o.collision_radius_m = rig.body_radius_m;
  }

  void export_world() {
    std::filesystem::create_directories(export_dir_);
    std::ofstream(std::filesystem::path(export_dir_) / "trees.csv")
        << trees_csv(simulator_->world().forest());
    std::ofstream(std::filesystem::path(export_dir_) / "world.ply")
        << world_ply(simulator_->world().forest());
    ctx_->log().info("wrote trees.csv and world.ply to ", export_dir_);
  }

  Context* ctx_ = nullptr;
  SimulatorOptions options_;
  std::unique_ptr<Simulator> simulator_;
  double duration_s_ = 0;
  bool stop_on_collision_ = false;
  bool trees_sent_ = false;
  std::string export_dir_;
  std::string rig_file_;
  std::int64_t stamp_offset_ns_ = 0;
  Time started_at_;
  Publisher<canopy_msgs::msg::StereoFrame> stereo_;
  Publisher<sensor_msgs::msg::Imu> imu_;
  Publisher<nav_msgs::msg::Odometry> truth_;
  Publisher<canopy_msgs::msg::DepthFrame> depth_;
  Publisher<tf2_msgs::msg::TFMessage> tf_static_;
  Publisher<canopy_msgs::msg::SimStatus> status_;
  Publisher<rosgraph_msgs::msg::Clock> clock_;
  Publisher<visualization_msgs::msg::MarkerArray> trees_;
};

}  // namespace canopy::sim

CANOPY_REGISTER_COMPONENT(canopy::sim::ForestSimComponent, "sim.forest",
                          "Simulated forest with a quadrotor, IMU and stereo camera; owns the sim clock");
