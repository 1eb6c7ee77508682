// The graph's `dds:` section: how this graph's processes meet on DDS.
#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "diagnostics.hpp"

namespace canopy::detail {

// Like ROS 2's ROS_AUTOMATIC_DISCOVERY_RANGE. `localhost` keeps every packet on
// 127.0.0.1 (the default, and what every test uses); `subnet` uses Fast DDS's
// builtin transports (multicast discovery on the LAN); `off` disables DDS.
enum class Discovery { localhost, subnet, off };
std::string_view to_string(Discovery discovery);
std::optional<Discovery> discovery_from_string(std::string_view text);

enum class Reliability { reliable, best_effort };
enum class Durability { volatile_, transient_local };

struct TopicQos {
  Reliability reliability = Reliability::reliable;
  std::size_t depth = 10;
  Durability durability = Durability::volatile_;
};

// What the graph's `dds.qos` says of one topic; unset fields keep the type's default.
struct TopicQosOverride {
  std::optional<Reliability> reliability;
  std::optional<std::size_t> depth;
  std::optional<Durability> durability;
};

// ROS 2's defaults: reliable, keep last 10, volatile; sensor data best effort, depth 5;
// submap snapshots reliable, transient local, depth 100.
TopicQos default_qos_for_type(const std::string& type);

struct DdsSettings {
  Discovery discovery = Discovery::localhost;
  std::vector<std::string> export_topics;       // also visible on DDS when all is in one process
  std::map<std::string, TopicQosOverride> qos;  // per topic

  TopicQos qos_for(const std::string& topic, const std::string& type) const;
  SourceLocation where;  // of the `dds:` key
};

// The DDS domain: ROS_DOMAIN_ID, default 0.
int dds_domain_from_environment();
// CANOPY_DISCOVERY, when set, overrides the graph's setting.
Discovery effective_discovery(const DdsSettings& settings);

}  // namespace canopy::detail
