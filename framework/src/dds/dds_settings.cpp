#include "dds/dds_settings.hpp"

#include <cstdlib>
#include <set>
#include <stdexcept>

namespace canopy::detail {

std::string_view to_string(Discovery discovery) {
  switch (discovery) {
    case Discovery::localhost:
      return "localhost";
    case Discovery::subnet:
      return "subnet";
    case Discovery::off:
      return "off";
  }
  return "?";
}

std::optional<Discovery> discovery_from_string(std::string_view text) {
  if (text == "localhost") return Discovery::localhost;
  if (text == "subnet") return Discovery::subnet;
  if (text == "off") return Discovery::off;
  return std::nullopt;
}

TopicQos default_qos_for_type(const std::string& type) {
  static const std::set<std::string> sensor_types = {
      "sensor_msgs/msg/Image",       "sensor_msgs/msg/CompressedImage", "sensor_msgs/msg/Imu",
      "sensor_msgs/msg/PointCloud2", "sensor_msgs/msg/CameraInfo",      "canopy_msgs/msg/StereoFrame"};
  if (sensor_types.contains(type)) return TopicQos{Reliability::best_effort, 5, Durability::volatile_};
  // Submap snapshots: late subscribers (another process, a viewer) rebuild the whole map.
  if (type == "canopy_msgs/msg/Submap")
    return TopicQos{Reliability::reliable, 100, Durability::transient_local};
  return TopicQos{};
}

TopicQos DdsSettings::qos_for(const std::string& topic, const std::string& type) const {
  // ROS 2's convention for static mounts: latched, so that a late reader still gets them.
  TopicQos q = topic == "/tf_static" ? TopicQos{Reliability::reliable, 100, Durability::transient_local}
                                     : default_qos_for_type(type);
  if (const auto it = qos.find(topic); it != qos.end()) {
    q.reliability = it->second.reliability.value_or(q.reliability);
    q.depth = it->second.depth.value_or(q.depth);
    q.durability = it->second.durability.value_or(q.durability);
  }
  return q;
}

int dds_domain_from_environment() {
  const char* id = std::getenv("ROS_DOMAIN_ID");
  if (id == nullptr || *id == '\0') return 0;
  char* end = nullptr;
  const long domain = std::strtol(id, &end, 10);
  if (*end != '\0' || domain < 0 || domain > 232) {
    throw std::runtime_error("ROS_DOMAIN_ID='" + std::string(id) + "' is not a domain id in [0, 232]");
  }
  return static_cast<int>(domain);
}

Discovery effective_discovery(const DdsSettings& settings) {
  const char* env = std::getenv("CANOPY_DISCOVERY");
  if (env == nullptr || *env == '\0') return settings.discovery;
  if (const auto d = discovery_from_string(env)) return *d;
  throw std::runtime_error("CANOPY_DISCOVERY='" + std::string(env) + "' must be localhost, subnet or off");
}

}  // namespace canopy::detail
