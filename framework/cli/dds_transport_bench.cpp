#include "dds_transport_bench.hpp"

#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "bench_statistics.hpp"
#include "canopy/msgs/sensor_msgs/Image.hpp"
#include "dds/participant_qos.hpp"

namespace canopy::detail {

using bench::percentile;
using bench::steady_ns;

namespace dds = eprosima::fastdds::dds;

namespace {

// Records the latency of every sample (send time travels in header.stamp).
class LatencyReader : public dds::DataReaderListener {
 public:
  void on_data_available(dds::DataReader* reader) override {
    sensor_msgs::msg::Image image;
    dds::SampleInfo info;
    while (reader->take_next_sample(&image, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const std::int64_t now = steady_ns();
      const std::int64_t sent =
          std::int64_t{image.header().stamp().sec()} * 1'000'000'000 + image.header().stamp().nanosec();
      const std::lock_guard lock(mutex);
      latencies_us.push_back(static_cast<double>(now - sent) * 1e-3);
      last_ns = now;
      changed.notify_all();
    }
  }
  std::mutex mutex;
  std::condition_variable changed;
  std::vector<double> latencies_us;
  std::int64_t last_ns = 0;
};

sensor_msgs::msg::Image payload(std::size_t bytes) {
  sensor_msgs::msg::Image image;
  image.encoding("mono8");
  image.width(static_cast<std::uint32_t>(bytes));
  image.height(1);
  image.step(static_cast<std::uint32_t>(bytes));
  image.data().assign(bytes, 0x5a);
  return image;
}

struct Measured {
  std::vector<double> latencies_us;
  double msgs_per_s = 0;
};

// `depth` samples of history; throughput runs reliable with KEEP_ALL so nothing is lost.
Measured measure(const std::string& transport, std::size_t bytes, const DdsTransportBenchOptions& options,
                 int domain) {
  const LoopbackTransports transports{transport == "dds_udp", transport == "dds_shm"};
  DdsParticipant sender(domain, localhost_participant_qos("canopy/bench/sender", transports));
  DdsParticipant receiver(domain, localhost_participant_qos("canopy/bench/receiver", transports));
  const auto& type = *msgs::find_message_type("sensor_msgs/msg/Image");
  Measured measured;
  {
    LatencyReader listener;
    const TopicQos qos{Reliability::reliable, 100, Durability::volatile_};
    auto* reader = receiver.create_reader("/bench/latency", type, qos, &listener);
    auto* writer = sender.create_writer("/bench/latency", type, qos);
    if (!wait_for_match(writer, std::chrono::seconds(10), reader))
      throw std::runtime_error(transport + ": writer and reader did not match");
    auto image = payload(bytes);
    const auto period = std::chrono::microseconds(bytes > 100000 ? 2000 : 500);
    for (int i = 0; i < options.latency_messages; ++i) {
      const std::int64_t now = steady_ns();
      image.header().stamp().sec(static_cast<std::int32_t>(now / 1'000'000'000));
      image.header().stamp().nanosec(static_cast<std::uint32_t>(now % 1'000'000'000));
      writer->write(&image, eprosima::fastrtps::rtps::c_InstanceHandle_Unknown);
      std::this_thread::sleep_for(period);
    }
    std::unique_lock lock(listener.mutex);
    listener.changed.wait_for(lock, std::chrono::seconds(2), [&] {
      return listener.latencies_us.size() >= static_cast<std::size_t>(options.latency_messages);
    });
    measured.latencies_us = listener.latencies_us;
    reader->set_listener(nullptr);
  }
  {
    LatencyReader listener;
    const TopicQos qos{Reliability::reliable, static_cast<std::size_t>(options.throughput_messages),
                       Durability::volatile_};
    auto* reader = receiver.create_reader("/bench/throughput", type, qos, &listener);
    auto* writer = sender.create_writer("/bench/throughput", type, qos);
    if (!wait_for_match(writer, std::chrono::seconds(10), reader))
      throw std::runtime_error(transport + ": writer and reader did not match");
    const auto image = payload(bytes);
    const std::int64_t start = steady_ns();
    for (int i = 0; i < options.throughput_messages; ++i) {
      writer->write(const_cast<sensor_msgs::msg::Image*>(&image),
                    eprosima::fastrtps::rtps::c_InstanceHandle_Unknown);
    }
    writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(10, 0));
    std::unique_lock lock(listener.mutex);
    listener.changed.wait_for(lock, std::chrono::seconds(5), [&] {
      return listener.latencies_us.size() >= static_cast<std::size_t>(options.throughput_messages);
    });
    const double seconds = static_cast<double>(listener.last_ns - start) * 1e-9;
    measured.msgs_per_s = seconds > 0 ? static_cast<double>(listener.latencies_us.size()) / seconds : 0.0;
    reader->set_listener(nullptr);
  }
  return measured;
}

}  // namespace

void run_dds_transport_bench(const DdsTransportBenchOptions& options, std::ostream& out) {
  eprosima::fastrtps::LibrarySettingsAttributes settings;
  settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);
  const int domain = dds_domain_from_environment();
  for (const std::string transport : {"dds_shm", "dds_udp"}) {
    for (const std::size_t bytes : options.payload_bytes) {
      const Measured m = measure(transport, bytes, options, domain);
      out << "{\"bench\":\"transport\",\"transport\":\"" << transport << "\",\"bytes\":" << bytes
          << ",\"subscribers\":1,\"samples\":" << m.latencies_us.size()
          << ",\"p50_us\":" << percentile(m.latencies_us, 0.5)
          << ",\"p99_us\":" << percentile(m.latencies_us, 0.99) << ",\"msgs_per_s\":" << m.msgs_per_s << "}\n"
          << std::flush;
    }
  }
}

}  // namespace canopy::detail
