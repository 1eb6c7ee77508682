// Takes samples of one catalog type from a DataReader, the one way every Canopy DDS
// reader does it: valid samples go to the caller; samples whose bytes did not decode
// (Fast DDS drops those inside take, see msgs::DecodeRejections) and samples that
// decode but fail validation are counted as rejected and logged at a bounded rate,
// so a flood of bad samples is neither a crash nor a flood of log lines.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "canopy/msgs/type_support.hpp"

namespace eprosima::fastdds::dds {
class DataReader;
}

namespace canopy::detail {

class SampleTaker {
 public:
  SampleTaker(const msgs::MessageTypeSupport& type, std::string topic)
      : type_(type), topic_(std::move(topic)) {}

  // Takes every available sample (call from the reader's on_data_available).
  void take_all(eprosima::fastdds::dds::DataReader* reader,
                const std::function<void(std::shared_ptr<void>)>& on_valid_sample);
  std::uint64_t rejected() const { return rejected_.load(); }
  const std::string& topic() const { return topic_; }

 private:
  void reject(std::uint64_t how_many, const std::string& problem);

  const msgs::MessageTypeSupport& type_;
  std::string topic_;
  std::atomic<std::uint64_t> rejected_{0};
};

}  // namespace canopy::detail
