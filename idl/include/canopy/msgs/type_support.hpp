// The message catalog at run time: every IDL type by name, with what the DDS
// transport and the `canopy topic` tools need — creating samples, the Fast DDS type,
// YAML printing and parsing, validation. Generated from idl/ at build time, so a new
// IDL file needs no hand-written code.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace YAML {
class Node;
}
namespace eprosima::fastdds::dds {
class TopicDataType;
}

namespace canopy::msgs {

struct MessageTypeSupport {
  std::string name;                   // ROS 2 form: "sensor_msgs/msg/Imu"
  std::string dds_name;               // registered DDS type name: "sensor_msgs::msg::dds_::Imu_"
  std::shared_ptr<void> (*create)();  // a default-constructed sample
  eprosima::fastdds::dds::TopicDataType* (*make_dds_type)();  // caller owns (wrap in TypeSupport)
  // YAML of every field; numeric lists longer than `max_elements` are cut (0 = never).
  std::string (*to_yaml)(const void* sample, std::size_t max_elements);
  // Sets the fields present in `node`; throws std::invalid_argument naming the field.
  void (*from_yaml)(const YAML::Node& node, void* sample);
  // "" when the sample is valid, else what is wrong (NaN values, image size ≠ step × height, …).
  std::string (*validate)(const void* sample);
  // "" when `payload` (CDR with its encapsulation header) is well formed, else what is
  // wrong with it (cdr_check.hpp); the registered Fast DDS type runs it before decoding.
  std::string (*check_cdr)(const std::uint8_t* payload, std::size_t size);
  void (*fill_test_pattern)(void* sample, std::uint32_t seed);  // every field set, for tests
  bool (*equal)(const void* a, const void* b);
};

// Fast DDS drops a sample whose bytes its type support refuses to decode, and tells
// the reader nothing. Canopy's type supports check the bytes first (cdr_check.hpp) and
// charge each refusal to the DecodeRejections in scope on the thread that takes the
// sample (Fast DDS decodes inside DataReader::take_next_sample), or to a process-wide
// count when none is in scope.
struct DecodeRejections {
  std::uint64_t count = 0;
  std::string last_problem;  // type and what was wrong, of the newest refusal
};
class DecodeRejectionScope {
 public:
  explicit DecodeRejectionScope(DecodeRejections& into);
  ~DecodeRejectionScope();
  DecodeRejectionScope(const DecodeRejectionScope&) = delete;
  DecodeRejectionScope& operator=(const DecodeRejectionScope&) = delete;

 private:
  DecodeRejections* previous_;
};
void note_decode_rejection(std::string_view type, std::string_view problem);
std::uint64_t unscoped_decode_rejections();

// Every catalog type, in name order.
const std::vector<MessageTypeSupport>& catalog();
// By ROS name ("sensor_msgs/msg/Imu" or "sensor_msgs/Imu") or DDS name; nullptr if unknown.
const MessageTypeSupport* find_message_type(std::string_view name);
std::vector<std::string> catalog_names();

}  // namespace canopy::msgs
