#include "dds/topic_tools.hpp"

#include <fastdds/rtps/builtin/data/ReaderProxyData.h>
#include <fastdds/rtps/builtin/data/WriterProxyData.h>
#include <yaml-cpp/yaml.h>
#include <deque>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <iomanip>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "dds/participant.hpp"
#include "dds/sample_taker.hpp"
#include "diagnostics.hpp"

namespace canopy::detail {

namespace dds = eprosima::fastdds::dds;

namespace {

class DiscoveryListener : public dds::DomainParticipantListener {
 public:
  void on_publisher_discovery(dds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    record(info.info.topicName().to_string(), info.info.typeName().to_string(), true,
           info.status == eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERED_WRITER);
  }
  void on_subscriber_discovery(dds::DomainParticipant*,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
    record(info.info.topicName().to_string(), info.info.typeName().to_string(), false,
           info.status == eprosima::fastrtps::rtps::ReaderDiscoveryInfo::DISCOVERED_READER);
  }

  std::vector<DiscoveredTopic> topics() const {
    const std::lock_guard lock(mutex_);
    std::vector<DiscoveredTopic> out;
    for (const auto& [name, topic] : topics_) out.push_back(topic);
    return out;
  }

  std::optional<std::string> publisher_type(const std::string& topic) const {
    const std::lock_guard lock(mutex_);
    const auto it = topics_.find(topic);
    if (it == topics_.end() || it->second.publishers == 0) return std::nullopt;
    return it->second.type;
  }

 private:
  void record(const std::string& dds_topic, const std::string& dds_type, bool publisher, bool discovered) {
    const std::lock_guard lock(mutex_);
    auto& topic = topics_[ros_topic_name(dds_topic)];
    topic.topic = ros_topic_name(dds_topic);
    topic.type = ros_type_name(dds_type);
    (publisher ? topic.publishers : topic.subscribers) += discovered ? 1 : 0;
  }

  mutable std::mutex mutex_;
  std::map<std::string, DiscoveredTopic> topics_;
};

const msgs::MessageTypeSupport& catalog_type(const std::string& name) {
  const auto* type = msgs::find_message_type(name);
  if (type == nullptr) {
    throw std::invalid_argument("unknown message type '" + name +
                                "'; catalog types: " + join_candidates(name, msgs::catalog_names()));
  }
  return *type;
}

// The catalog type of `topic`: as given, or the type its publishers announce.
const msgs::MessageTypeSupport& resolve_type(const std::string& topic,
                                             const std::optional<std::string>& given,
                                             std::chrono::milliseconds wait, const StopControl& stop) {
  if (given) return catalog_type(*given);
  DiscoveryListener listener;
  DdsParticipant participant(effective_discovery({}), dds_domain_from_environment(), "canopy/topic",
                             &listener);
  const auto deadline = std::chrono::steady_clock::now() + wait;
  while (std::chrono::steady_clock::now() < deadline && !stop.requested()) {
    if (auto type = listener.publisher_type(topic)) return catalog_type(*type);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  throw std::runtime_error("no publisher of " + topic + " was seen within " + std::to_string(wait.count()) +
                           " ms; give the type to read it anyway");
}

// A best-effort reader matches reliable and best-effort writers alike.
TopicQos reader_qos() { return TopicQos{Reliability::best_effort, 100, Durability::volatile_}; }

// Calls `on_sample` for every valid sample taken, from Fast DDS's thread; counts the rejected.
class CallbackReader : public dds::DataReaderListener {
 public:
  CallbackReader(const msgs::MessageTypeSupport& type, const std::string& topic,
                 std::function<void(const void*)> on_sample)
      : taker_(type, topic), on_sample_(std::move(on_sample)) {}
  void on_data_available(dds::DataReader* reader) override {
    taker_.take_all(reader, [&](const std::shared_ptr<void>& sample) { on_sample_(sample.get()); });
  }
  std::uint64_t rejected() const { return taker_.rejected(); }

 private:
  SampleTaker taker_;
  std::function<void(const void*)> on_sample_;
};

}  // namespace

std::vector<DiscoveredTopic> discover_topics(std::chrono::milliseconds wait, const StopControl& stop) {
  DiscoveryListener listener;
  {
    DdsParticipant participant(effective_discovery({}), dds_domain_from_environment(), "canopy/topic",
                               &listener);
    stop.wait_for(wait);
  }
  return listener.topics();
}

void echo_topic(const EchoOptions& options, std::ostream& out, const StopControl& stop) {
  const auto& type = resolve_type(options.topic, options.type, options.discovery_wait, stop);
  std::mutex mutex;
  std::condition_variable printed;
  int count = 0;
  CallbackReader listener(type, options.topic, [&](const void* sample) {
    const std::lock_guard lock(mutex);
    if (options.count > 0 && count >= options.count) return;
    out << type.to_yaml(sample, options.max_elements) << "---" << std::endl;
    ++count;
    printed.notify_all();
  });
  DdsParticipant participant(effective_discovery({}), dds_domain_from_environment(), "canopy/topic/echo");
  auto* reader = participant.create_reader(options.topic, type, reader_qos(), &listener);
  while (!stop.requested()) {
    std::unique_lock lock(mutex);
    if (options.count > 0 && count >= options.count) break;
    printed.wait_for(lock, std::chrono::milliseconds(50));
  }
  reader->set_listener(nullptr);
}

void hz_topic(const HzOptions& options, std::ostream& out, const StopControl& stop) {
  const auto& type = resolve_type(options.topic, options.type, options.discovery_wait, stop);
  std::mutex mutex;
  std::deque<std::chrono::steady_clock::time_point> arrivals;
  CallbackReader listener(type, options.topic, [&](const void*) {
    const std::lock_guard lock(mutex);
    arrivals.push_back(std::chrono::steady_clock::now());
    while (arrivals.size() > static_cast<std::size_t>(options.window) + 1) arrivals.pop_front();
  });
  DdsParticipant participant(effective_discovery({}), dds_domain_from_environment(), "canopy/topic/hz");
  auto* reader = participant.create_reader(options.topic, type, reader_qos(), &listener);
  const auto end = options.duration ? std::chrono::steady_clock::now() + *options.duration
                                    : std::chrono::steady_clock::time_point::max();
  while (!stop.wait_for(std::chrono::seconds(1)) && std::chrono::steady_clock::now() < end) {
    const std::lock_guard lock(mutex);
    const std::string rejected =
        listener.rejected() ? ", " + std::to_string(listener.rejected()) + " rejected" : std::string();
    if (arrivals.size() < 2) {
      out << "no new messages" << rejected << std::endl;
      continue;
    }
    const double span = std::chrono::duration<double>(arrivals.back() - arrivals.front()).count();
    out << "average rate: " << std::fixed << std::setprecision(3)
        << static_cast<double>(arrivals.size() - 1) / span << " Hz (window " << arrivals.size() - 1 << ")"
        << rejected << std::endl;
  }
  reader->set_listener(nullptr);
}

void pub_topic(const PubOptions& options, std::ostream& out, const StopControl& stop) {
  const auto& type = catalog_type(options.type);
  auto sample = type.create();
  YAML::Node fields;
  try {
    fields = YAML::Load(options.yaml);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument("cannot parse the message YAML: " + std::string(e.what()));
  }
  type.from_yaml(fields, sample.get());
  if (const std::string problem = type.validate(sample.get()); !problem.empty()) {
    throw std::invalid_argument("the message is invalid: " + problem);
  }
  DdsParticipant participant(effective_discovery({}), dds_domain_from_environment(), "canopy/topic/pub");
  auto* writer = participant.create_writer(options.topic, type, TopicQos{});
  // Wait for a subscriber (in slices, so Ctrl-C still ends it); publish anyway when nobody listens.
  const auto match_deadline = std::chrono::steady_clock::now() + options.match_wait;
  while (!wait_for_match(writer, std::chrono::milliseconds(50)) && !stop.requested() &&
         std::chrono::steady_clock::now() < match_deadline) {
  }
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(1.0 / options.rate_hz));
  auto next = std::chrono::steady_clock::now();
  for (int sent = 0; (options.count == 0 || sent < options.count) && !stop.requested(); ++sent) {
    if (writer->write(sample.get(), eprosima::fastrtps::rtps::c_InstanceHandle_Unknown) !=
        ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("writing " + options.topic + " failed");
    }
    out << "publishing #" << sent + 1 << " on " << options.topic << std::endl;
    next += period;
    const auto wait = next - std::chrono::steady_clock::now();
    if (wait > std::chrono::steady_clock::duration::zero() && stop.wait_for(wait)) break;
  }
  // Reliable delivery of the last samples before the writer goes away.
  writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(1, 0));
}

}  // namespace canopy::detail
