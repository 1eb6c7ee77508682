#include "canopy/msgs/transforms.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "canopy/msgs/eigen.hpp"
#include "canopy/msgs/stamp.hpp"

namespace canopy::msgs {

tf2_msgs::msg::TFMessage tf_message(const std::vector<FrameTransform>& transforms, Time stamp) {
  tf2_msgs::msg::TFMessage message;
  for (const FrameTransform& t : transforms) {
    geometry_msgs::msg::TransformStamped m;
    m.header().stamp(to_msg(stamp));
    m.header().frame_id(t.parent);
    m.child_frame_id(t.child);
    m.transform(to_transform(t.T_parent_child));
    message.transforms().push_back(std::move(m));
  }
  return message;
}

std::string optical_axis_text(const Eigen::Isometry3d& T_parent_camera) {
  const Eigen::Vector3d axis = T_parent_camera.linear().col(2);
  std::ostringstream text;
  const auto rounded = [](double v) { return std::round(v * 1000) / 1000 + 0.0; };  // + 0.0: no "-0"
  text << "(" << rounded(axis.x()) << ", " << rounded(axis.y()) << ", " << rounded(axis.z()) << ")";
  return text.str();
}

void StaticTransforms::add(const tf2_msgs::msg::TFMessage& message) {
  for (const auto& t : message.transforms()) {
    const Eigen::Isometry3d T = to_eigen(t.transform());
    if (!T.matrix().allFinite()) {
      tell("ignored the mount of " + t.child_frame_id() + " in " + t.header().frame_id() + " on " + topic_ +
               ": it is not finite",
           true);
      continue;
    }
    std::erase_if(known_, [&](const FrameTransform& k) { return k.child == t.child_frame_id(); });
    known_.push_back({t.header().frame_id(), t.child_frame_id(), T});
  }
}

std::optional<Eigen::Isometry3d> StaticTransforms::find(const std::string& parent, const std::string& child,
                                                        Time now) {
  for (const FrameTransform& k : known_) {
    if (k.parent == parent && k.child == child) return k.T_parent_child;
    if (k.parent == child && k.child == parent) return k.T_parent_child.inverse();
  }
  if (!first_miss_) {
    first_miss_ = now;
    tell("waiting for the mount of " + child + " in " + parent + " on " + topic_, false);
  }
  if (now - *first_miss_ > timeout_) {
    throw std::runtime_error("no transform " + parent + " → " + child + " on topic '" +
                             (topic_.empty() ? std::string("(unbound)") : topic_) + "' after waiting " +
                             std::to_string(timeout_.count() / 1'000'000) +
                             " ms: bind the rig's /tf_static (published by sim.forest or dataset.euroc)");
  }
  return std::nullopt;
}

}  // namespace canopy::msgs
