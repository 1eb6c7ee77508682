// recorder.flight — writes what a flight leaves behind for evaluation into `directory`:
//   truth.tum, estimate.tum, reference.tum, keyframes.tum (TUM trajectories; see
//   tum_trajectory.hpp; keyframes: the estimator's keyframes as finally estimated, see
//   keyframe_trajectory.hpp),
//   flight.json (mission outcome, collisions, distance, duration, speeds, map size,
//   planning times), and logs a progress line every progress_period_s.
//   inputs: truth (nav_msgs/msg/Odometry): the simulator's ground truth
//           estimate (nav_msgs/msg/Odometry, optional), update (canopy_msgs/msg/EstimatorUpdate,
//           optional), reference (canopy_msgs/msg/ReferenceUpdate,
//           optional), mission (canopy_msgs/msg/MissionStatus, optional), sim_status
//           (canopy_msgs/msg/SimStatus, optional), map_status (canopy_msgs/msg/MapStatus,
//           optional), planner_status (canopy_msgs/msg/PlannerStatus, optional)
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "canopy/component.hpp"
#include "canopy/msgs/canopy_msgs/EstimatorUpdate.hpp"
#include "canopy/msgs/canopy_msgs/MapStatus.hpp"
#include "canopy/msgs/canopy_msgs/MissionStatus.hpp"
#include "canopy/msgs/canopy_msgs/PlannerStatus.hpp"
#include "canopy/msgs/canopy_msgs/ReferenceUpdate.hpp"
#include "canopy/msgs/canopy_msgs/SimStatus.hpp"
#include "canopy/msgs/eigen.hpp"
#include "canopy/msgs/nav_msgs/Odometry.hpp"
#include "canopy/msgs/stamp.hpp"
#include "canopy/recorder/flight_statistics.hpp"
#include "canopy/recorder/keyframe_trajectory.hpp"
#include "canopy/recorder/reference_sampler.hpp"
#include "canopy/recorder/tum_trajectory.hpp"

namespace canopy::recorder {
namespace {

PoseSample pose_of(const nav_msgs::msg::Odometry& o) {
  return {msgs::from_msg(o.header().stamp()).seconds(), msgs::to_eigen(o.pose().pose().position()),
          msgs::to_eigen(o.pose().pose().orientation())};
}

std::string json_text(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += static_cast<unsigned char>(c) < 0x20 ? ' ' : c;
  }
  return out + "\"";
}

class FlightRecorder final : public Component {
 public:
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    directory_ = ctx.param("directory", "", "folder for the files (created when missing); required");
    if (directory_.empty()) {
      throw std::invalid_argument(
          "parameter directory is required: the folder to write the flight's files to");
    }
    const double period =
        ctx.param("sample_period_s", 0.02, "keep one truth and estimate pose per this period (0: all) [s]",
                  Bounds::range(0, 10));
    truth_decimator_ = Decimator(period);
    estimate_decimator_ = Decimator(period);
    const double progress = ctx.param("progress_period_s", 10.0,
                                      "log a progress line this often (0: never) [s]", Bounds::range(0, 1e6));
    ctx.subscribe<nav_msgs::msg::Odometry>(
        "truth", [this](const nav_msgs::msg::Odometry& o) { on_truth(o); },
        SubscribeOptions{.queue_depth = 50, .policy = QueuePolicy::block, .description = "ground truth"});
    ctx.subscribe<nav_msgs::msg::Odometry>(
        "estimate",
        [this](const nav_msgs::msg::Odometry& o) {
          if (estimate_decimator_.keep(msgs::from_msg(o.header().stamp()).ns))
            estimate_.push_back(pose_of(o));
        },
        SubscribeOptions{.queue_depth = 50,
                         .policy = QueuePolicy::block,
                         .required = false,
                         .description = "state estimate"});
    ctx.subscribe<canopy_msgs::msg::EstimatorUpdate>(
        "update",
        [this](const canopy_msgs::msg::EstimatorUpdate& u) {
          for (const auto& s : u.changed_states()) {
            keyframes_.update(s.id(), s.keyframe(),
                              {msgs::from_msg(s.stamp()).seconds(), msgs::to_eigen(s.pose().position()),
                               msgs::to_eigen(s.pose().orientation())});
          }
        },
        SubscribeOptions{.queue_depth = 20,
                         .policy = QueuePolicy::block,
                         .required = false,
                         .description = "the estimator's updates (keyframes as re-estimated)"});
    ctx.subscribe<canopy_msgs::msg::ReferenceUpdate>(
        "reference", [this](const canopy_msgs::msg::ReferenceUpdate& r) { on_reference(r); },
        SubscribeOptions{.queue_depth = 10,
                         .policy = QueuePolicy::block,
                         .required = false,
                         .description = "the controller's reference"});
    ctx.subscribe<canopy_msgs::msg::MissionStatus>(
        "mission", [this](const canopy_msgs::msg::MissionStatus& s) { mission_ = s; },
        SubscribeOptions{.queue_depth = 4, .required = false, .description = "mission progress"});
    ctx.subscribe<canopy_msgs::msg::SimStatus>(
        "sim_status", [this](const canopy_msgs::msg::SimStatus& s) { on_sim_status(s); },
        SubscribeOptions{.queue_depth = 4, .required = false, .description = "collisions"});
    ctx.subscribe<canopy_msgs::msg::MapStatus>(
        "map_status", [this](const canopy_msgs::msg::MapStatus& s) { map_ = s; },
        SubscribeOptions{.queue_depth = 4, .required = false, .description = "map size"});
    ctx.subscribe<canopy_msgs::msg::PlannerStatus>(
        "planner_status",
        [this](const canopy_msgs::msg::PlannerStatus& s) { planning_ms_.push_back(s.planning_ms()); },
        SubscribeOptions{.queue_depth = 20,
                         .policy = QueuePolicy::block,
                         .required = false,
                         .description = "planning attempts"});
    if (progress > 0) {
      ctx.timer("progress", std::chrono::nanoseconds(static_cast<std::int64_t>(progress * 1e9)),
                [this] { log_progress(); });
    }
  }

  void start() override {
    std::error_code error;
    std::filesystem::create_directories(directory_, error);
    if (error) {
      throw std::runtime_error("cannot create the folder '" + directory_ +
                               "' (parameter directory): " + error.message());
    }
    began_wall_ = std::chrono::steady_clock::now();
    began_sim_ = ctx_->now();
  }

  void stop() override {
    write_tum(directory_ + "/truth.tum", truth_);
    write_tum(directory_ + "/estimate.tum", estimate_);
    write_tum(directory_ + "/reference.tum", reference_);
    write_tum(directory_ + "/keyframes.tum", keyframes_.samples());
    write_flight_json();
    ctx_->log().info("wrote ", truth_.size(), " truth, ", estimate_.size(), " estimated, ", reference_.size(),
                     " reference and ", keyframes_.size(), " keyframe poses to ", directory_);
  }

 private:
  void on_truth(const nav_msgs::msg::Odometry& o) {
    const PoseSample pose = pose_of(o);
    flight_.add(pose.t, pose.position, msgs::to_eigen(o.twist().twist().linear()).norm());
    if (truth_decimator_.keep(msgs::from_msg(o.header().stamp()).ns)) truth_.push_back(pose);
  }

  void on_reference(const canopy_msgs::msg::ReferenceUpdate& r) {
    const double t0 = msgs::from_msg(r.trajectory().header().stamp()).seconds();
    std::vector<PoseSample> states;
    states.reserve(r.trajectory().states().size());
    for (const auto& s : r.trajectory().states()) {
      states.push_back({t0 + s.t(), msgs::to_eigen(s.position()), msgs::to_eigen(s.orientation())});
    }
    const double now = msgs::from_msg(r.header().stamp()).seconds();
    if (!reference_.empty() && !(now > reference_.back().t)) return;
    if (const auto sample = sample_reference(states, now)) reference_.push_back(*sample);
  }

  void on_sim_status(const canopy_msgs::msg::SimStatus& s) {
    collisions_ = s.collisions();
    if (s.collisions() > 0) last_contact_with_ = s.last_contact_with();
  }

  void log_progress() {
    const double sim_s = (ctx_->now() - began_sim_).count() * 1e-9;
    const double wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - began_wall_).count();
    char line[200];
    std::snprintf(line, sizeof line, "flown %.1f m, goals %u/%u, sim %.1f s, %.2fx real time, %u collisions",
                  flight_.distance_m(), mission_ ? mission_->goals_reached() : 0u,
                  mission_ ? mission_->goals_total() : 0u, sim_s, wall_s > 0 ? sim_s / wall_s : 0.0,
                  collisions_);
    ctx_->log().info(line);
  }

  void write_flight_json() const {
    const Distribution v = flight_.speeds();
    const Distribution planning = summarise(planning_ms_);
    const char* state = !mission_                ? "none"
                        : mission_->state() == 1 ? "completed"
                        : mission_->state() == 2 ? "failed"
                                                 : "running";
    char numbers[1024];
    std::snprintf(numbers, sizeof numbers,
                  "\"goals_reached\":%u,\"goals_total\":%u},\"collisions\":%u,\"distance_m\":%.3f,"
                  "\"duration_sim_s\":%.3f,\"speed\":{\"max\":%.3f,\"mean\":%.3f,\"q25\":%.3f,\"q50\":%.3f,"
                  "\"q75\":%.3f},\"map\":{\"submaps\":%u,\"memory_bytes\":%llu,\"frames_integrated\":%llu,"
                  "\"frames_dropped\":%llu},\"planning\":{\"attempts\":%zu,\"mean_ms\":%.3f,\"p50_ms\":%.3f,"
                  "\"max_ms\":%.3f}",
                  mission_ ? mission_->goals_reached() : 0u, mission_ ? mission_->goals_total() : 0u,
                  collisions_, flight_.distance_m(), flight_.duration_s(), v.max, v.mean, v.q25, v.q50, v.q75,
                  map_ ? map_->submaps() : 0u,
                  static_cast<unsigned long long>(map_ ? map_->memory_bytes() : 0),
                  static_cast<unsigned long long>(map_ ? map_->frames_integrated() : 0),
                  static_cast<unsigned long long>(map_ ? map_->frames_dropped() : 0), planning_ms_.size(),
                  planning.mean, planning.q50, planning.max);
    const std::string path = directory_ + "/flight.json";
    std::ofstream out(path);
    out << "{\"mission\":{\"state\":\"" << state
        << "\",\"completed\":" << (mission_ && mission_->state() == 1 ? "true" : "false")
        << ",\"message\":" << json_text(mission_ ? mission_->message() : "") << "," << numbers
        << ",\"last_contact_with\":" << json_text(last_contact_with_) << "}\n";
    out.flush();
    if (!out.good()) throw std::runtime_error("cannot write '" + path + "'");
  }

  Context* ctx_ = nullptr;
  std::string directory_;
  Decimator truth_decimator_{0}, estimate_decimator_{0};
  std::vector<PoseSample> truth_, estimate_, reference_;
  KeyframeTrajectory keyframes_;
  FlightStatistics flight_;
  std::optional<canopy_msgs::msg::MissionStatus> mission_;
  std::optional<canopy_msgs::msg::MapStatus> map_;
  std::vector<double> planning_ms_;
  std::uint32_t collisions_ = 0;
  std::string last_contact_with_;
  std::chrono::steady_clock::time_point began_wall_;
  Time began_sim_{};
};

}  // namespace
}  // namespace canopy::recorder

CANOPY_REGISTER_COMPONENT(canopy::recorder::FlightRecorder, "recorder.flight",
                          "writes a flight's trajectories (TUM), outcome and statistics for evaluation");
