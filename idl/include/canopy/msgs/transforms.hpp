// Rigid transforms between named frames as tf2_msgs/TFMessage carries them (the ROS 2
// /tf_static convention: one message with every static mount, transient-local).
#pragma once

#include <Eigen/Geometry>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "canopy/time.hpp"
#include "tf2_msgs/msg/TFMessage.h"

namespace canopy::msgs {

struct FrameTransform {
  std::string parent, child;
  Eigen::Isometry3d T_parent_child = Eigen::Isometry3d::Identity();  // the child frame in the parent frame
};

tf2_msgs::msg::TFMessage tf_message(const std::vector<FrameTransform>& transforms, Time stamp);

// A camera mount's optical axis (its z) in the parent frame, to 3 decimals: "(0.985, 0, -0.174)",
// for log lines that say which camera a component received.
std::string optical_axis_text(const Eigen::Isometry3d& T_parent_camera);

// The static mounts a consumer has received (every /tf_static message, accumulated), for
// data that may arrive before them: `find` answers nullopt while it waits and throws
// once it has waited longer than the timeout, naming the transform and the topic. What
// the consumer should know goes to `note` (its log): that it began to wait ("waiting for
// the mount of C1 in S on /tf_static", once), and, as a problem, every non-finite
// transform ignored.
class StaticTransforms {
 public:
  using Note = std::function<void(const std::string& what, bool problem)>;
  StaticTransforms(std::string topic, Duration timeout, Note note = {})
      : topic_(std::move(topic)), timeout_(timeout), note_(std::move(note)) {}

  void add(const tf2_msgs::msg::TFMessage& message);
  // `now`: the time of the data that needs the transform (the timeout runs from the first miss).
  std::optional<Eigen::Isometry3d> find(const std::string& parent, const std::string& child, Time now);

 private:
  void tell(const std::string& what, bool problem) const {
    if (note_) note_(what, problem);
  }

  std::string topic_;
  Duration timeout_;
  Note note_;
  std::vector<FrameTransform> known_;
  std::optional<Time> first_miss_;
};

}  // namespace canopy::msgs
