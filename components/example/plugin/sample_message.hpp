// The example family's topic type is canopy_msgs/msg/ScalarStamped (so its topics
// can cross processes over DDS); the core library works on plain Samples.
#pragma once

#include "canopy/example/sample.hpp"
#include "canopy/msgs/canopy_msgs/ScalarStamped.hpp"
#include "canopy/msgs/stamp.hpp"

namespace canopy::example {

using SampleMessage = canopy_msgs::msg::ScalarStamped;

inline SampleMessage to_message(const Sample& sample) {
  SampleMessage message;
  message.header().stamp(msgs::to_msg(Time{sample.stamp_ns}));
  message.value(sample.value);
  return message;
}

inline Sample to_sample(const SampleMessage& message) {
  return Sample{msgs::from_msg(message.header().stamp()).ns, message.value()};
}

}  // namespace canopy::example
