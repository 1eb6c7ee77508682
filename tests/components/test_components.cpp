// Components that exercise the framework in tests (not shipped on the plugin path).
//   test.worker      in: ScalarStamped -> out: ScalarStamped, seeded work inline or as background jobs,
//                    plus a timer output `ticks` (interleaves timers and messages)
//   test.faulty      in: ScalarStamped -> out: ScalarStamped (value = its message count), throws on
//                    every `fail_every`-th
//   test.slow_stop   stop() takes `stop_delay_s`
//   test.text_sink   in: std::string (a second message type, for type checks)
//   test.stopper     in: ScalarStamped, ends the run after `count` messages (passed: each of them,
//                    the last one with the stop request)
//   test.loop_log    in: odometry, estimator update, submap poses, anchored trajectory: one line
//                    each, in the order they arrive (the SLAM update contract's graph test)
#include <chrono>
#include <fstream>
#include <map>
#include <random>
#include <stdexcept>
#include <thread>

#include <signal.h>
#include <unistd.h>

#include <cinttypes>
#include <cstdio>
#include "canopy/component.hpp"

#include "canopy/msgs/all.hpp"
#include "canopy/msgs/canopy_msgs/AttitudeThrust.hpp"
#include "canopy/msgs/canopy_msgs/DepthFrame.hpp"
#include "canopy/msgs/canopy_msgs/EstimatorUpdate.hpp"
#include "canopy/msgs/canopy_msgs/StereoFrame.hpp"
#include "canopy/msgs/canopy_msgs/SubmapPoses.hpp"
#include "canopy/msgs/canopy_msgs/Trajectory.hpp"
#include "canopy/msgs/eigen.hpp"
#include "canopy/msgs/nav_msgs/Odometry.hpp"
#include "canopy/msgs/sensor_msgs/Image.hpp"
#include "canopy/msgs/stamp.hpp"
#include "sample_message.hpp"

namespace canopy::testing {

using example::Sample;
using example::SampleMessage;
using example::to_message;
using example::to_sample;

// Seeded busy work whose result depends on every draw.
double seeded_work(double input, std::int64_t seed, std::int64_t iterations) {
  std::mt19937_64 rng(static_cast<std::uint64_t>(seed) ^ std::hash<double>{}(input));
  std::uniform_real_distribution<double> draw(-1.0, 1.0);
  double acc = input;
  for (std::int64_t i = 0; i < iterations; ++i) acc = 0.5 * acc + draw(rng);
  return acc;
}

class Worker final : public Component {
 public:
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    seed_ = ctx.param<std::int64_t>("seed", 7, "seed of the work", Bounds::at_least(0));
    iterations_ =
        ctx.param<std::int64_t>("iterations", 100, "draws per message", Bounds::range(0, 10'000'000));
    background_ = ctx.param("background", false, "do the work in background jobs");
    out_ = ctx.publisher<SampleMessage>("out", "work results");
    ticks_ = ctx.publisher<SampleMessage>("ticks", "timer firings");
    ctx.subscribe<SampleMessage>(
        "in", [this](const SampleMessage& m) { on_sample(to_sample(m)); },
        SubscribeOptions{.queue_depth = 1000, .policy = QueuePolicy::block, .description = "inputs"});
    ctx.timer("tick", std::chrono::milliseconds(7), [this] {
      ticks_.publish(to_message(Sample{ctx_->now().ns, ++tick_count_}));
    });
  }

 private:
  void on_sample(const Sample& s) {
    if (!background_) {
      out_.publish(to_message(Sample{s.stamp_ns, seeded_work(s.value, seed_, iterations_)}));
      return;
    }
    const auto seed = seed_, iterations = iterations_;
    ctx_->run_in_background(
        "work", [value = s.value, seed, iterations] { return seeded_work(value, seed, iterations); },
        [this, stamp = s.stamp_ns](double result) {
          out_.publish(to_message(Sample{stamp, result}));
        });
  }

  Context* ctx_ = nullptr;
  std::int64_t seed_ = 7, iterations_ = 100;
  bool background_ = false;
  double tick_count_ = 0;
  Publisher<SampleMessage> out_, ticks_;
};

class Faulty final : public Component {
 public:
  void configure(Context& ctx) override {
    fail_every_ =
        ctx.param<std::int64_t>("fail_every", 3, "throw on every N-th message", Bounds::at_least(1));
    out_ = ctx.publisher<SampleMessage>("out");
    ctx.subscribe<SampleMessage>("in", [this](const SampleMessage& m) {
      const Sample s = to_sample(m);
      if (++count_ % fail_every_ == 0)
        throw std::runtime_error("deliberate failure #" + std::to_string(count_));
      out_.publish(to_message(Sample{s.stamp_ns, static_cast<double>(count_)}));
    });
  }

 private:
  std::int64_t fail_every_ = 3, count_ = 0;
  Publisher<SampleMessage> out_;
};

class SlowStop final : public Component {
 public:
  void configure(Context& ctx) override {
    delay_s_ = ctx.param("stop_delay_s", 0.0, "how long stop() takes", Bounds::range(0, 60));
  }
  void stop() override { std::this_thread::sleep_for(std::chrono::duration<double>(delay_s_)); }

 private:
  double delay_s_ = 0;
};

class TextSink final : public Component {
 public:
  void configure(Context& ctx) override {
    ctx.subscribe<std::string>(
        "in", [](const std::string&) {}, SubscribeOptions{.required = false, .description = "any text"});
  }
};

class Stopper final : public Component {
 public:
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    count_ = ctx.param<std::int64_t>("count", 10, "messages before ending the run", Bounds::at_least(1));
    passed_ =
        ctx.publisher<SampleMessage>("passed", "each message received, the last one with the stop request");
    ctx.subscribe<SampleMessage>("in", [this](const SampleMessage& m) {
      if (seen_ >= count_) return;
      passed_.publish(m);
      if (++seen_ == count_) ctx_->request_stop("received " + std::to_string(seen_) + " messages");
    });
  }

 private:
  Context* ctx_ = nullptr;
  Publisher<SampleMessage> passed_;
  std::int64_t count_ = 10, seen_ = 0;
};

class ImageSink final : public Component {
 public:
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    ctx.subscribe<sensor_msgs::msg::Image>("in", [this](const sensor_msgs::msg::Image& image) {
      ctx_->log().info("image ", ++count_, ": ", image.width(), "x", image.height(), " ", image.encoding());
    });
  }

 private:
  Context* ctx_ = nullptr;
  int count_ = 0;
};

// Logs each depth frame with the camera and range it carries.
class DepthSink final : public Component {
 public:
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    ctx.subscribe<canopy_msgs::msg::DepthFrame>("in", [this](const canopy_msgs::msg::DepthFrame& frame) {
      ctx_->log().info("depth ", ++count_, ": ", frame.depth().width(), "x", frame.depth().height(), " ",
                       frame.depth().encoding(), ", f ", frame.info().k()[0], " px, range ",
                       frame.max_range_m(), " m");
    });
  }

 private:
  Context* ctx_ = nullptr;
  int count_ = 0;
};

// One optional input per catalog type with a boolean field (the types a malformed
// boolean byte used to crash) and Image; writes "port count" per message to `path`.
class BooleanTypesSink final : public Component {
 public:
  void configure(Context& ctx) override {
    out_.open(ctx.param<std::string>("path", "", "file that gets a line per received message"));
    listen<canopy_msgs::msg::EstimatorUpdate>(ctx, "estimator_update");
    listen<canopy_msgs::msg::PlannerStatus>(ctx, "planner_status");
    listen<canopy_msgs::msg::SimStatus>(ctx, "sim_status");
    listen<canopy_msgs::msg::StateEstimate>(ctx, "state_estimate");
    listen<canopy_msgs::msg::Submap>(ctx, "submap");
    listen<octomap_msgs::msg::Octomap>(ctx, "octomap");
    listen<sensor_msgs::msg::CameraInfo>(ctx, "camera_info");
    listen<sensor_msgs::msg::Image>(ctx, "image");
    listen<sensor_msgs::msg::PointCloud2>(ctx, "point_cloud");
    listen<sensor_msgs::msg::RegionOfInterest>(ctx, "roi");
    listen<visualization_msgs::msg::Marker>(ctx, "marker");
  }

 private:
  template <class T>
  void listen(Context& ctx, const char* port) {
    ctx.subscribe<T>(
        port, [this, port](const T&) { out_ << port << " " << ++counts_[port] << std::endl; },
        SubscribeOptions{.queue_depth = 200, .required = false});
  }

  std::ofstream out_;
  std::map<std::string, int> counts_;
};

class KillSelf final : public Component {
 public:
  void configure(Context& ctx) override {
    count_ =
        ctx.param<std::int64_t>("count", 5, "messages before the process kills itself", Bounds::at_least(1));
    ctx.subscribe<SampleMessage>("in", [this](const SampleMessage&) {
      if (++seen_ == count_) kill(getpid(), SIGKILL);
    });
  }

 private:
  std::int64_t count_ = 5, seen_ = 0;
};

class AttitudePattern final : public Component {
 public:
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    pitch_deg_ = ctx.param("pitch_deg", 5.0, "forward pitch during the first second", Bounds::range(-30, 30));
    thrust_n_ = ctx.param("thrust_n", 14.8, "collective thrust [N]", Bounds::range(0, 100));
    out_ = ctx.publisher<canopy_msgs::msg::AttitudeThrust>("out");
    ctx.timer("command", std::chrono::milliseconds(20), [this] {
      const double pitch = ctx_->now().seconds() < 1.0 ? pitch_deg_ * M_PI / 180 : 0.0;
      canopy_msgs::msg::AttitudeThrust command;
      // Pitch about the body y axis (left): positive tips the nose down, accelerating forward.
      command.attitude(
          msgs::to_quaternion(Eigen::Quaterniond(Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()))));
      command.thrust(thrust_n_ / std::cos(pitch));
      out_.publish(std::move(command));
    });
  }

 private:
  Context* ctx_ = nullptr;
  double pitch_deg_ = 5, thrust_n_ = 14.8;
  Publisher<canopy_msgs::msg::AttitudeThrust> out_;
};

// Writes lines to `path` from start() to stop().
class LineWriter {
 public:
  void open(const std::string& path) {
    file_ = std::fopen(path.c_str(), "w");
    if (file_ == nullptr) throw std::runtime_error("cannot open " + path);
  }
  void write(const char* line) {
    if (file_ != nullptr) std::fputs(line, file_);
  }
  ~LineWriter() {
    if (file_ != nullptr) std::fclose(file_);
  }

 private:
  std::FILE* file_ = nullptr;
};

class TruthLog final : public Component {
 public:
  void configure(Context& ctx) override {
    path_ = ctx.param("path", "truth.txt", "output file");
    ctx.subscribe<nav_msgs::msg::Odometry>(
        "in",
        [this](const nav_msgs::msg::Odometry& o) {
          char line[256];
          const auto& p = o.pose().pose().position();
          const auto& q = o.pose().pose().orientation();
          std::snprintf(line, sizeof line, "%d.%09u %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n",
                        o.header().stamp().sec(), o.header().stamp().nanosec(), p.x(), p.y(), p.z(), q.x(),
                        q.y(), q.z(), q.w());
          out_.write(line);
        },
        SubscribeOptions{.queue_depth = 1000, .policy = QueuePolicy::block, .description = "ground truth"});
  }
  void start() override { out_.open(path_); }

 private:
  std::string path_;
  LineWriter out_;
};

// Lines, in arrival order:
//   odometry <stamp ns> <x> <y> <z>
//   update <stamp ns> <loop 0|1> <changed keyframe ids, comma-separated> <edges from-to, comma-separated>
//   submaps <stamp ns> <id:x:y:z, comma-separated>
//   anchored <stamp ns> <plan id> <x> <y> <z> of its last state
class LoopLog final : public Component {
 public:
  void configure(Context& ctx) override {
    path_ = ctx.param("path", "loop_log.txt", "output file");
    const SubscribeOptions all{.queue_depth = 1000, .policy = QueuePolicy::block, .description = "every one"};
    ctx.subscribe<nav_msgs::msg::Odometry>(
        "odometry",
        [this](const nav_msgs::msg::Odometry& o) {
          const auto& p = o.pose().pose().position();
          line("odometry " + ns(o.header().stamp()) + " " + number(p.x()) + " " + number(p.y()) + " " +
               number(p.z()));
        },
        all);
    ctx.subscribe<canopy_msgs::msg::EstimatorUpdate>(
        "update",
        [this](const canopy_msgs::msg::EstimatorUpdate& u) {
          std::string keyframes, edges;
          for (const auto& state : u.changed_states())
            if (state.keyframe()) keyframes += (keyframes.empty() ? "" : ",") + std::to_string(state.id());
          for (const auto& e : u.covisibility())
            edges +=
                (edges.empty() ? "" : ",") + std::to_string(e.from_id()) + "-" + std::to_string(e.to_id());
          line("update " + ns(u.header().stamp()) + " " + (u.loop_closure() ? "1 " : "0 ") +
               (keyframes.empty() ? "-" : keyframes) + " " + (edges.empty() ? "-" : edges));
        },
        all);
    ctx.subscribe<canopy_msgs::msg::SubmapPoses>(
        "submap_poses",
        [this](const canopy_msgs::msg::SubmapPoses& poses) {
          std::string submaps;
          for (const auto& m : poses.submaps()) {
            const auto& p = m.pose().position();
            submaps += (submaps.empty() ? "" : ",") + std::to_string(m.id()) + ":" + number(p.x()) + ":" +
                       number(p.y()) + ":" + number(p.z());
          }
          line("submaps " + ns(poses.header().stamp()) + " " + (submaps.empty() ? "-" : submaps));
        },
        all);
    ctx.subscribe<canopy_msgs::msg::Trajectory>(
        "anchored",
        [this](const canopy_msgs::msg::Trajectory& t) {
          if (t.states().empty()) return;
          const auto& p = t.states().back().position();
          line("anchored " + ns(t.header().stamp()) + " " + std::to_string(t.plan_id()) + " " +
               number(p.x()) + " " + number(p.y()) + " " + number(p.z()));
        },
        all);
  }
  void start() override { out_.open(path_); }

 private:
  static std::string ns(const builtin_interfaces::msg::Time& stamp) {
    return std::to_string(msgs::from_msg(stamp).ns);
  }
  static std::string number(double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%.9g", value);
    return text;
  }
  void line(const std::string& text) { out_.write((text + "\n").c_str()); }

  std::string path_;
  LineWriter out_;
};

class FrameDigest final : public Component {
 public:
  void configure(Context& ctx) override {
    path_ = ctx.param("path", "frames.txt", "output file");
    ctx.subscribe<canopy_msgs::msg::StereoFrame>(
        "in",
        [this](const canopy_msgs::msg::StereoFrame& f) {
          char line[128];
          std::snprintf(line, sizeof line, "%d.%09u %ux%u %016" PRIx64 " %016" PRIx64 "\n",
                        f.header().stamp().sec(), f.header().stamp().nanosec(), f.left().width(),
                        f.left().height(), fnv(f.left().data()), fnv(f.right().data()));
          out_.write(line);
        },
        SubscribeOptions{.queue_depth = 100, .policy = QueuePolicy::block, .description = "frames"});
  }
  void start() override { out_.open(path_); }

 private:
  static std::uint64_t fnv(const std::vector<std::uint8_t>& data) {
    std::uint64_t h = 0xcbf29ce484222325ULL;
    for (const auto b : data) h = (h ^ b) * 0x100000001b3ULL;
    return h;
  }
  std::string path_;
  LineWriter out_;
};

// Submaps as a hostile or broken publisher might send them: `count` samples whose
// OctoMap data is `bytes` bytes of `fill`, with id `octomap_id`.
class SubmapSource final : public Component {
 public:
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    bytes_ = ctx.param<std::int64_t>("bytes", 40, "OctoMap data size", Bounds::range(0, 100000000));
    fill_ = ctx.param<std::int64_t>("fill", 255, "the value of every data byte", Bounds::range(0, 255));
    count_ = ctx.param<std::int64_t>("count", 1, "samples to send, one per 0.1 s", Bounds::range(0, 1000));
    id_ = ctx.param<std::string>("octomap_id", "OcTree", "the octomap message's id");
    out_ = ctx.publisher<canopy_msgs::msg::Submap>("out");
    ctx.timer("publish", std::chrono::milliseconds(100), [this] {
      if (sent_ >= count_) return;
      canopy_msgs::msg::Submap m;
      m.header().stamp(msgs::to_msg(ctx_->now()));
      m.id(static_cast<std::uint64_t>(7 + sent_));
      m.version(1);
      m.pose().orientation().w(1);
      m.octomap().binary(true);
      m.octomap().id(id_);
      m.octomap().resolution(0.1);
      m.octomap().data().assign(static_cast<std::size_t>(bytes_), static_cast<char>(fill_));
      out_.publish(std::move(m));
      ++sent_;
    });
  }

 private:
  Context* ctx_ = nullptr;
  Publisher<canopy_msgs::msg::Submap> out_;
  std::int64_t bytes_ = 40, fill_ = 255, count_ = 1, sent_ = 0;
  std::string id_;
};

class LineTrajectory final : public Component {
 public:
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    from_ = ctx.param("from", std::vector<double>{0, 0, 1.5}, "start point in W [m]");
    to_ = ctx.param("to", std::vector<double>{5, 0, 1.5}, "end point in W [m]");
    duration_s_ = ctx.param("duration_s", 4.0, "time from start to end [s]", Bounds::range(0.1, 1000));
    delay_s_ = ctx.param("delay_s", 0.5, "publish after this much graph time [s]", Bounds::range(0, 100));
    out_ = ctx.publisher<canopy_msgs::msg::Trajectory>("out");
    ctx.timer("publish", std::chrono::milliseconds(50), [this] { maybe_publish(); });
  }

 private:
  void maybe_publish() {
    if (sent_ || ctx_->now().seconds() < delay_s_) return;
    sent_ = true;
    const Eigen::Vector3d a(from_[0], from_[1], from_[2]), b(to_[0], to_[1], to_[2]);
    const double yaw = std::atan2(b.y() - a.y(), b.x() - a.x()), T = duration_s_;
    canopy_msgs::msg::Trajectory trajectory;
    trajectory.header().stamp(msgs::to_msg(ctx_->now()));
    trajectory.header().frame_id("W");
    for (double t = 0; t <= T + 1e-9; t += 0.05) {
      // Minimum jerk: s = 10τ³ − 15τ⁴ + 6τ⁵ with its derivatives.
      const double u = t / T, s = u * u * u * (10 - 15 * u + 6 * u * u);
      const double ds = 30 * u * u * (1 - u) * (1 - u) / T, dds = 60 * u * (1 - u) * (1 - 2 * u) / (T * T);
      canopy_msgs::msg::TrajectoryState state;
      state.t(t);
      state.position(msgs::to_point(a + s * (b - a)));
      state.orientation(
          msgs::to_quaternion(Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()))));
      state.velocity(msgs::to_vector3(ds * (b - a)));
      state.acceleration(msgs::to_vector3(dds * (b - a)));
      trajectory.states().push_back(state);
    }
    out_.publish(std::move(trajectory));
  }

  Context* ctx_ = nullptr;
  std::vector<double> from_, to_;
  double duration_s_ = 4, delay_s_ = 0.5;
  bool sent_ = false;
  Publisher<canopy_msgs::msg::Trajectory> out_;
};

}  // namespace canopy::testing

CANOPY_REGISTER_COMPONENT(canopy::testing::Worker, "test.worker",
                          "Seeded work, inline or in background jobs");
CANOPY_REGISTER_COMPONENT(canopy::testing::Faulty, "test.faulty", "Throws on every N-th message");
CANOPY_REGISTER_COMPONENT(canopy::testing::SlowStop, "test.slow_stop", "stop() takes a while");
CANOPY_REGISTER_COMPONENT(canopy::testing::TextSink, "test.text_sink", "Subscribes to std::string");
CANOPY_REGISTER_COMPONENT(canopy::testing::Stopper, "test.stopper", "Ends the run after N messages");
CANOPY_REGISTER_COMPONENT(canopy::testing::LoopLog, "test.loop_log",
                          "Logs odometry, estimator updates, submap poses and anchored trajectories");
CANOPY_REGISTER_COMPONENT(canopy::testing::ImageSink, "test.image_sink", "Logs the images it receives");
CANOPY_REGISTER_COMPONENT(canopy::testing::DepthSink, "test.depth_sink", "Logs the depth frames it receives");
CANOPY_REGISTER_COMPONENT(canopy::testing::BooleanTypesSink, "test.boolean_types_sink",
                          "Counts messages of the catalog types with boolean fields");
CANOPY_REGISTER_COMPONENT(canopy::testing::KillSelf, "test.kill_self",
                          "SIGKILLs its process after N messages");
CANOPY_REGISTER_COMPONENT(canopy::testing::AttitudePattern, "test.attitude_pattern",
                          "Pitch forward, then level");
CANOPY_REGISTER_COMPONENT(canopy::testing::TruthLog, "test.truth_log", "Writes ground-truth poses to a file");
CANOPY_REGISTER_COMPONENT(canopy::testing::FrameDigest, "test.frame_digest",
                          "Writes a hash of every stereo frame");
CANOPY_REGISTER_COMPONENT(canopy::testing::SubmapSource, "test.submap_source",
                          "Sends submaps with the OctoMap data it is told to");
CANOPY_REGISTER_COMPONENT(canopy::testing::LineTrajectory, "test.line_trajectory",
                          "A minimum-jerk straight line");
