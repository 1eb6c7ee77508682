// submapper.octomap — keyframe-anchored OctoMap submaps (Section III-E of the paper).
//   inputs:  depth  (canopy_msgs/msg/DepthFrame, 32FC1 metres, NaN invalid): the camera's
//                   intrinsics and the depth's range come with each frame
//            tf_static (tf2_msgs/msg/TFMessage): the depth camera's mount in the body frame
//            update (canopy_msgs/msg/EstimatorUpdate): keyframes and re-estimated states
//   outputs: submaps (canopy_msgs/msg/Submap): the active submap at publish_rate_hz when it
//            changed, each frozen submap once; octree as octomap_msgs binary data
//            poses   (canopy_msgs/msg/SubmapPoses) whenever an update moves a submap
//            cloud   (sensor_msgs/msg/PointCloud2) occupied voxel centres of all submaps in W,
//                    with the active submap's snapshots, for viewers
//            status  (canopy_msgs/msg/MapStatus) at publish_rate_hz: memory per submap and in
//                    total, frames integrated and dropped (also logged at stop)
// At stop it can write the merged mesh of all submaps (export_mesh), each placed by
// its keyframe's latest pose.
// A depth frame is integrated with the estimator state of exactly its stamp; frames
// wait for that state and are dropped (counted, logged) after state_timeout_s, and
// wait for their camera's mount (an error after mount_timeout_s).
#include <deque>
#include <fstream>
#include <limits>
#include <map>
#include <optional>

#include <cstring>
#include "canopy/component.hpp"
#include "canopy/msgs/canopy_msgs/DepthFrame.hpp"
#include "canopy/msgs/canopy_msgs/EstimatorUpdate.hpp"
#include "canopy/msgs/canopy_msgs/MapStatus.hpp"
#include "canopy/msgs/canopy_msgs/Submap.hpp"
#include "canopy/msgs/canopy_msgs/SubmapPoses.hpp"
#include "canopy/msgs/depth_frame.hpp"
#include "canopy/msgs/eigen.hpp"
#include "canopy/msgs/image_view.hpp"
#include "canopy/msgs/sensor_msgs/PointCloud2.hpp"
#include "canopy/msgs/stamp.hpp"
#include "canopy/msgs/tf2_msgs/TFMessage.hpp"
#include "canopy/msgs/transforms.hpp"
#include "canopy/submapper/submap_collection.hpp"

namespace canopy::submapper {

class SubmapperComponent final : public Component {
 public:
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    ctx.params(options_);
    const double cap = ctx.param("max_range_m", 0.0,
                                 "integrate no farther than this [m] (0: as far as each depth frame's range)",
                                 Bounds::range(0, 100));
    options_.max_range_m = cap > 0 ? cap : std::numeric_limits<double>::infinity();
    mount_timeout_s_ =
        ctx.param("mount_timeout_s", 5.0,
                  "an error when a depth frame's camera mount has not come on tf_static by then [s]",
                  Bounds::range(0.01, 600));
    state_timeout_ns_ = static_cast<std::int64_t>(
        ctx.param("state_timeout_s", 1.0, "drop a depth frame whose state has not come by then [s]",
                  Bounds::range(0.01, 60)) *
        1e9);
    export_mesh_ =
        ctx.param("export_mesh", "",
                  "write the merged mesh of all submaps (PLY) here at stop ('' = don't; allow for it in the "
                  "graph's stop_timeout_s)");
    const double rate = ctx.param("publish_rate_hz", 2.0, "republish the active submap this often [Hz]",
                                  Bounds::range(0.01, 100));
    submaps_out_ = ctx.publisher<canopy_msgs::msg::Submap>("submaps", "submap snapshots");
    poses_out_ = ctx.publisher<canopy_msgs::msg::SubmapPoses>("poses", "poses of all submaps");
    cloud_out_ = ctx.publisher<sensor_msgs::msg::PointCloud2>(
        "cloud", "occupied voxel centres in W (x, y, z float32)");
    status_out_ = ctx.publisher<canopy_msgs::msg::MapStatus>("status", "memory and frame counts");
    ctx.subscribe<canopy_msgs::msg::DepthFrame>(
        "depth", [this](const std::shared_ptr<const canopy_msgs::msg::DepthFrame>& d) { on_depth(d); },
        SubscribeOptions{.queue_depth = 10, .description = "depth frames (32FC1) with their camera"});
    ctx.subscribe<tf2_msgs::msg::TFMessage>(
        "tf_static",
        [this](const tf2_msgs::msg::TFMessage& m) {
          mounts_->add(m);
          integrate_pending();
        },
        SubscribeOptions{.queue_depth = 10, .policy = QueuePolicy::block, .description = "sensor mounts"});
    ctx.subscribe<canopy_msgs::msg::EstimatorUpdate>(
        "update", [this](const canopy_msgs::msg::EstimatorUpdate& u) { on_update(u); },
        SubscribeOptions{
            .queue_depth = 50, .policy = QueuePolicy::block, .description = "estimator updates"});
    ctx.timer("publish", period_of_rate(rate), [this] { publish_active(); });
  }

  void start() override {
    map_.emplace(options_);
    mounts_.emplace(ctx_->input_topic("tf_static"), seconds_to_duration(mount_timeout_s_),
                    [this](const std::string& note, bool problem) {
                      problem ? ctx_->log().warn(note) : ctx_->log().info(note);
                    });
  }

  void stop() override {
    if (map_ && !export_mesh_.empty()) write_mesh();
    if (map_) {
      ctx_->log().info(map_->size(), " submaps, ", map_->memory_bytes(), " bytes; ", integrated_,
                       " frames integrated, ", dropped_, " dropped without a state");
    }
  }

 private:
  void on_depth(const std::shared_ptr<const canopy_msgs::msg::DepthFrame>& depth) {
    const msgs::ImageView<float> view(depth->depth(), "32FC1");  // throws, with the reason, when malformed
    std::string error;
    msgs::depth_intrinsics(*depth, &error);
    if (!error.empty()) throw std::invalid_argument("depth frame without a usable camera: " + error);
    pending_.push_back(depth);
    integrate_pending();
  }

  void on_update(const canopy_msgs::msg::EstimatorUpdate& update) {
    std::vector<std::pair<std::uint64_t, Eigen::Isometry3d>> changed;
    for (const auto& s : update.changed_states()) {
      const Eigen::Isometry3d T_WS = msgs::to_eigen(s.pose());
      states_[msgs::from_msg(s.stamp()).ns] = T_WS;
      changed.emplace_back(s.id(), T_WS);
      if (s.keyframe() && (!last_keyframe_ || s.id() > *last_keyframe_)) {
        last_keyframe_ = s.id();
        if (const auto created = map_->add_keyframe(s.id(), T_WS); created && *created > 0) {
          publish_submap(*created - 1, update.header().stamp());  // the previous one is now frozen: once
        }
      }
    }
    bool moved = false;
    {
      auto timer = ctx_->time_stage("submap pose update");
      moved = !map_->update_poses(changed).empty();
    }
    if (moved) publish_poses(update.header().stamp());
    while (states_.size() > 500) states_.erase(states_.begin());  // recent states suffice for matching
    integrate_pending();
  }

  void integrate_pending() {
    const std::int64_t newest_state = states_.empty() ? 0 : states_.rbegin()->first;
    while (!pending_.empty()) {
      const auto& depth = pending_.front();
      const std::int64_t stamp = msgs::from_msg(depth->header().stamp()).ns;
      const std::string& camera = depth->header().frame_id();
      // The wait for the mount runs on the newest frame's time.
      const auto T_SC = mounts_->find(body_frame_, camera, msgs::from_msg(pending_.back()->header().stamp()));
      if (!T_SC) return;
      const auto state = states_.find(stamp);
      if (state != states_.end() && map_->size() > 0) {
        const msgs::ImageView<float> view(depth->depth(), "32FC1");
        const msgs::PinholeIntrinsics c = msgs::depth_intrinsics(*depth, nullptr);
        const DepthImage image{
            c.width, c.height, c.fx, c.fy, c.cx, c.cy, view.row(0).data(), depth->max_range_m()};
        if (depth->depth().step() == depth->depth().width() * 4) {
          IntegrationReport report;
          {
            auto timer = ctx_->time_stage("integration");
            report = map_->integrate(image, state->second, *T_SC);
          }
          if (integrated_++ == 0) {
            ctx_->log().info("integrating the depth of ", camera, ": ", c.width, "×", c.height, ", f ", c.fx,
                             " px, up to ", report.range_m, " m, optical axis in S ",
                             msgs::optical_axis_text(*T_SC));
          }
        } else {
          ctx_->log().warn("skipped a depth frame with padded rows (step ", depth->depth().step(), ")");
        }
      } else if (newest_state - stamp <= state_timeout_ns_ || states_.empty()) {
        return;  // its state may still come
      } else if (log_this_occurrence(++dropped_)) {
        ctx_->log().warn("dropped the depth frame of ", to_string(Time{stamp}),
                         ": no estimator state with its stamp (", dropped_, " dropped so far)");
      }
      pending_.pop_front();
    }
  }

  canopy_msgs::msg::Submap submap_message(std::size_t i, const builtin_interfaces::msg::Time& stamp) const {
    canopy_msgs::msg::Submap m;
    m.header().stamp(stamp);
    m.header().frame_id("W");
    m.id(map_->id(i));
    m.anchor_state_id(map_->anchor_state(i));
    m.pose(msgs::to_pose(map_->T_WK(i)));
    m.version(map_->version(i));
    m.frozen(map_->frozen(i));
    m.octomap().header(m.header());
    m.octomap().binary(true);
    m.octomap().id("OcTree");
    m.octomap().resolution(options_.resolution_m);
    const std::string data = map_->binary(i);
    m.octomap().data(std::vector<std::int8_t>(data.begin(), data.end()));
    return m;
  }

  void publish_submap(std::size_t i, const builtin_interfaces::msg::Time& stamp) {
    auto timer = ctx_->time_stage("submap serialisation");
    submaps_out_.publish(submap_message(i, stamp));
    published_version_[i] = map_->version(i);
  }

  void publish_status() {
    canopy_msgs::msg::MapStatus status;
    status.header().stamp(msgs::to_msg(ctx_->now()));
    status.header().frame_id("W");
    status.submaps(static_cast<std::uint32_t>(map_->size()));
    status.memory_bytes(map_->memory_bytes());
    for (std::size_t i = 0; i < map_->size(); ++i) status.submap_bytes().push_back(map_->memory_bytes(i));
    status.frames_integrated(integrated_);
    status.frames_dropped(dropped_);
    status_out_.publish(std::move(status));
  }

  void publish_active() {
    if (map_ && status_out_.has_subscribers()) publish_status();
    if (!map_ || map_->size() == 0) return;
    const std::size_t active = map_->size() - 1;
    if (published_version_.contains(active) && published_version_[active] == map_->version(active)) return;
    published_version_[active] = map_->version(active);
    const auto stamp = msgs::to_msg(ctx_->now());
    if (submaps_out_.has_subscribers()) publish_submap(active, stamp);
    if (cloud_out_.has_subscribers()) publish_cloud(stamp);
  }

  void publish_cloud(const builtin_interfaces::msg::Time& stamp) {
    std::vector<float> xyz;
    for (std::size_t i = 0; i < map_->size(); ++i) {
      for (const Eigen::Vector3d& c : map_->occupied_voxels_W(i)) {
        xyz.insert(xyz.end(),
                   {static_cast<float>(c.x()), static_cast<float>(c.y()), static_cast<float>(c.z())});
      }
    }
    sensor_msgs::msg::PointCloud2 cloud;
    cloud.header().stamp(stamp);
    cloud.header().frame_id("W");
    cloud.height(1);
    cloud.width(static_cast<std::uint32_t>(xyz.size() / 3));
    for (std::uint32_t k = 0; k < 3; ++k) {
      sensor_msgs::msg::PointField field;
      field.name(std::string(1, static_cast<char>('x' + k)));
      field.offset(4 * k);
      field.datatype(7);  // FLOAT32
      field.count(1);
      cloud.fields().push_back(field);
    }
    cloud.point_step(12);
    cloud.row_step(12 * cloud.width());
    cloud.is_dense(true);
    cloud.data().resize(xyz.size() * sizeof(float));
    std::memcpy(cloud.data().data(), xyz.data(), cloud.data().size());
    cloud_out_.publish(std::move(cloud));
  }

  void publish_poses(const builtin_interfaces::msg::Time& stamp) {
    canopy_msgs::msg::SubmapPoses m;
    m.header().stamp(stamp);
    m.header().frame_id("W");
    for (std::size_t i = 0; i < map_->size(); ++i) {
      canopy_msgs::msg::SubmapPose p;
      p.id(map_->id(i));
      p.anchor_state_id(map_->anchor_state(i));
      p.pose(msgs::to_pose(map_->T_WK(i)));
      p.version(map_->version(i));
      m.submaps().push_back(p);
    }
    poses_out_.publish(std::move(m));
  }

  void write_mesh() {
    TriangleMesh merged;
    for (std::size_t i = 0; i < map_->size(); ++i) {
      const TriangleMesh m = map_->mesh_W(i);
      merged.vertices.insert(merged.vertices.end(), m.vertices.begin(), m.vertices.end());
    }
    std::ofstream out(export_mesh_);
    out << mesh_ply(merged);
    if (!out) {
      ctx_->log().error("cannot write the mesh to '", export_mesh_, "' (parameter export_mesh)");
      return;
    }
    ctx_->log().info("wrote ", merged.triangles(), " triangles to ", export_mesh_);
  }

  Context* ctx_ = nullptr;
  std::string export_mesh_;
  SubmapperOptions options_;
  const std::string body_frame_ = "S";  // the estimator's states are poses of S
  double mount_timeout_s_ = 5;
  std::optional<msgs::StaticTransforms> mounts_;
  std::int64_t state_timeout_ns_ = 1'000'000'000;
  std::optional<SubmapCollection> map_;
  std::map<std::int64_t, Eigen::Isometry3d> states_;  // recent estimator states by stamp
  std::deque<std::shared_ptr<const canopy_msgs::msg::DepthFrame>> pending_;
  std::optional<std::uint64_t> last_keyframe_;
  std::map<std::size_t, std::uint32_t> published_version_;
  std::uint64_t integrated_ = 0, dropped_ = 0;
  Publisher<canopy_msgs::msg::Submap> submaps_out_;
  Publisher<canopy_msgs::msg::SubmapPoses> poses_out_;
  Publisher<sensor_msgs::msg::PointCloud2> cloud_out_;
  Publisher<canopy_msgs::msg::MapStatus> status_out_;
};

}  // namespace canopy::submapper

CANOPY_REGISTER_COMPONENT(canopy::submapper::SubmapperComponent, "submapper.octomap",
                          "Keyframe-anchored OctoMap occupancy submaps that follow SLAM re-estimation");
