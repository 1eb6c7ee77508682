// One Fast DDS participant per process, configured for the graph's discovery range,
// with helpers to create ROS 2-style writers and readers (topic /a/b is DDS topic
// rt/a/b, type pkg::msg::dds_::Type_). Fast DDS headers stay inside participant.cpp.
#pragma once

#include <chrono>
#include <map>
#include <memory>
#include <set>
#include <string>

#include "canopy/msgs/type_support.hpp"
#include "dds/dds_settings.hpp"

namespace eprosima::fastdds::dds {
class DomainParticipant;
class DomainParticipantQos;
class DomainParticipantListener;
class Publisher;
class Subscriber;
class Topic;
class DataWriter;
class DataReader;
class DataReaderListener;
}  // namespace eprosima::fastdds::dds

namespace canopy::detail {

std::string dds_topic_name(const std::string& topic);  // "/a/b" -> "rt/a/b"

// Waits until `writer` has matched a reader (and, when given, `reader` has matched a
// writer too: a writer can see its match before the reader knows it, and samples sent
// in between are lost). False when `timeout` passed first.
bool wait_for_match(eprosima::fastdds::dds::DataWriter* writer, std::chrono::milliseconds timeout,
                    eprosima::fastdds::dds::DataReader* reader = nullptr);
std::string ros_topic_name(const std::string& dds_topic);  // "rt/a/b" -> "/a/b" (others unchanged)
std::string ros_type_name(const std::string& dds_type);    // "pkg::msg::dds_::T_" -> "pkg/msg/T"

// Which transports a loopback-only participant gets (the default is both).
struct LoopbackTransports {
  bool udp = true;
  bool shm = true;
};

class DdsParticipant {
 public:
  // Throws std::runtime_error saying why Fast DDS refused (or that discovery is off).
  // With FASTRTPS_DEFAULT_PROFILES_FILE set, the user's XML default profile is used as is.
  DdsParticipant(Discovery discovery, int domain, const std::string& name,
                 eprosima::fastdds::dds::DomainParticipantListener* listener = nullptr);
  // With exactly these participant QoS (benchmarks choose their transports).
  DdsParticipant(int domain, const eprosima::fastdds::dds::DomainParticipantQos& qos);
  ~DdsParticipant();
  DdsParticipant(const DdsParticipant&) = delete;
  DdsParticipant& operator=(const DdsParticipant&) = delete;

  eprosima::fastdds::dds::DataWriter* create_writer(const std::string& topic,
                                                    const msgs::MessageTypeSupport& type,
                                                    const TopicQos& qos);
  eprosima::fastdds::dds::DataReader* create_reader(const std::string& topic,
                                                    const msgs::MessageTypeSupport& type, const TopicQos& qos,
                                                    eprosima::fastdds::dds::DataReaderListener* listener);
  eprosima::fastdds::dds::DomainParticipant* get() const { return participant_; }

 private:
  void create(int domain, const eprosima::fastdds::dds::DomainParticipantQos& qos,
              eprosima::fastdds::dds::DomainParticipantListener* listener);
  eprosima::fastdds::dds::Topic* topic(const std::string& name, const msgs::MessageTypeSupport& type);

  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
  std::set<std::string> registered_types_;
};

}  // namespace canopy::detail
