// `canopy topic list|echo|hz|pub`: the graph's topics (and anyone else's on the
// domain) seen through DDS, like `ros2 topic`. Types come from the IDL catalog, so
// every catalog type can be printed and published without hand-written code.
#pragma once

#include <chrono>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "stop_control.hpp"

namespace canopy::detail {

struct DiscoveredTopic {
  std::string topic;  // ROS form (/chatter), or the raw DDS name when not a ROS topic
  std::string type;   // ROS form (std_msgs/msg/String) when possible
  int publishers = 0;
  int subscribers = 0;
};

// Listens to discovery for `wait`; topics in name order.
std::vector<DiscoveredTopic> discover_topics(std::chrono::milliseconds wait, const StopControl& stop);

struct EchoOptions {
  std::string topic;
  std::optional<std::string> type;  // found by discovery when not given
  int count = 0;                    // 0 = until stopped
  std::size_t max_elements = 32;    // longer numeric lists are cut (0 = print all)
  std::chrono::milliseconds discovery_wait{5000};
};
// Prints each sample as YAML followed by "---". Throws std::runtime_error for an
// unknown type or a topic nobody publishes within the wait.
void echo_topic(const EchoOptions& options, std::ostream& out, const StopControl& stop);

struct HzOptions {
  std::string topic;
  std::optional<std::string> type;
  int window = 100;  // samples in the moving window
  std::chrono::milliseconds discovery_wait{5000};
  std::optional<std::chrono::milliseconds> duration;  // nullopt = until stopped
};
void hz_topic(const HzOptions& options, std::ostream& out, const StopControl& stop);

struct PubOptions {
  std::string topic;
  std::string type;
  std::string yaml;  // fields; unspecified ones keep their defaults
  double rate_hz = 1.0;
  int count = 0;                               // 0 = until stopped
  std::chrono::milliseconds match_wait{3000};  // wait this long for a subscriber before publishing
};
// Throws std::invalid_argument for a bad type or YAML (naming the field).
void pub_topic(const PubOptions& options, std::ostream& out, const StopControl& stop);

}  // namespace canopy::detail
