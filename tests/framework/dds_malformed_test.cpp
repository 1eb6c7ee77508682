// Malformed samples from a raw DDS peer (bytes written as they are, under the real
// type names): a boolean byte of 2, a truncated payload, a sequence length of
// 0xffffffff. Every reader — the bridge and `canopy topic echo` — stays up, counts
// exactly what it dropped, logs a few lines and goes on delivering valid samples.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fstream>
#include <future>
#include <thread>

#include "canopy/msgs/all.hpp"
#include "dds/participant.hpp"
#include "host.hpp"
#include "test_support.hpp"

namespace canopy::detail {
namespace {

namespace dds = eprosima::fastdds::dds;
using Bytes = std::vector<std::uint8_t>;
using ::testing::HasSubstr;

// A Fast DDS type that writes a byte vector as the payload, registered under a
// catalog type's DDS name: what a buggy or hostile peer on the network can send.
class RawBytesType : public dds::TopicDataType {
 public:
  explicit RawBytesType(const std::string& dds_name) {
    setName(dds_name.c_str());
    m_typeSize = 1024;
    m_isGetKeyDefined = false;
  }
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    const auto& bytes = *static_cast<const Bytes*>(data);
    if (payload->max_size < bytes.size()) payload->reserve(static_cast<std::uint32_t>(bytes.size()));
    std::copy(bytes.begin(), bytes.end(), payload->data);
    payload->length = static_cast<std::uint32_t>(bytes.size());
    return true;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t*, void*) override { return false; }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    return [data] { return static_cast<std::uint32_t>(static_cast<const Bytes*>(data)->size()); };
  }
  void* createData() override { return new Bytes(); }
  void deleteData(void* data) override { delete static_cast<Bytes*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

dds::DataWriter* raw_writer(DdsParticipant& peer, const std::string& topic,
                            const msgs::MessageTypeSupport& type) {
  dds::TypeSupport support(new RawBytesType(type.dds_name));
  EXPECT_EQ(support.register_type(peer.get()), ReturnCode_t::RETCODE_OK);
  auto* dds_topic = peer.get()->create_topic(dds_topic_name(topic), type.dds_name, dds::TOPIC_QOS_DEFAULT);
  dds::DataWriterQos qos = dds::DATAWRITER_QOS_DEFAULT;
  qos.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  qos.history().depth = 200;
  return peer.get()->create_publisher(dds::PUBLISHER_QOS_DEFAULT)->create_datawriter(dds_topic, qos);
}

// A valid sample of `type`, as Fast DDS serialises it.
Bytes valid_bytes(const msgs::MessageTypeSupport& type) {
  auto sample = type.create();
  if (type.name == "sensor_msgs/msg/Image") {
    auto& image = *static_cast<sensor_msgs::msg::Image*>(sample.get());
    image.encoding("mono8");
    image.width(2);
    image.height(2);
    image.step(2);
    image.data().assign(4, 9);
  } else {
    type.fill_test_pattern(sample.get(), 11);
  }
  EXPECT_EQ(type.validate(sample.get()), "") << type.name;
  std::unique_ptr<dds::TopicDataType> support(type.make_dds_type());
  eprosima::fastrtps::rtps::SerializedPayload_t payload(support->getSerializedSizeProvider(sample.get())());
  EXPECT_TRUE(support->serialize(sample.get(), &payload));
  return {payload.data, payload.data + payload.length};
}

// 100 malformed variants of `valid`, cycling through the kinds the type allows.
std::vector<Bytes> malformed_variants(const msgs::MessageTypeSupport& type, const Bytes& valid) {
  std::vector<Bytes> kinds;
  for (std::size_t at = 4; at < valid.size(); ++at) {  // a boolean byte of 2 (an octet twin)
    Bytes bad = valid;
    bad[at] = 2;
    if (type.check_cdr(bad.data(), bad.size()).find("boolean byte 2") != std::string::npos) {
      kinds.push_back(bad);
      break;
    }
  }
  kinds.emplace_back(valid.begin(), valid.begin() + static_cast<std::ptrdiff_t>(valid.size() / 2));
  for (std::size_t at = 4; at + 4 <= valid.size(); at += 4) {  // a length of 0xffffffff
    Bytes bad = valid;
    std::fill_n(bad.begin() + static_cast<std::ptrdiff_t>(at), 4, 0xff);
    if (type.check_cdr(bad.data(), bad.size()).find("do not fit") != std::string::npos) {
      kinds.push_back(bad);
      break;
    }
  }
  // Image has no boolean (is_bigendian is an octet); RegionOfInterest no length.
  EXPECT_GE(kinds.size(), 2u) << type.name;
  std::vector<Bytes> variants;
  for (std::size_t i = 0; i < 100; ++i) variants.push_back(kinds[i % kinds.size()]);
  return variants;
}

int count_lines_with(const std::string& text, const std::string& needle) {
  int lines = 0;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines += line.find(needle) != std::string::npos;
  return lines;
}

struct Port {
  const char* name;
  const char* type;
};
const Port kPorts[] = {
    {"estimator_update", "canopy_msgs/msg/EstimatorUpdate"},
    {"planner_status", "canopy_msgs/msg/PlannerStatus"},
    {"sim_status", "canopy_msgs/msg/SimStatus"},
    {"state_estimate", "canopy_msgs/msg/StateEstimate"},
    {"submap", "canopy_msgs/msg/Submap"},
    {"octomap", "octomap_msgs/msg/Octomap"},
    {"camera_info", "sensor_msgs/msg/CameraInfo"},
    {"image", "sensor_msgs/msg/Image"},
    {"point_cloud", "sensor_msgs/msg/PointCloud2"},
    {"roi", "sensor_msgs/msg/RegionOfInterest"},
    {"marker", "visualization_msgs/msg/Marker"},
};

TEST(MalformedSamples, TheBridgeDropsAndCountsThemAndKeepsDelivering) {
  test::isolate_dds_domain();
  test::TempDir dir;
  const std::string received = (dir.path() / "received.txt").string();
  std::string exports, qos, inputs;
  for (const Port& port : kPorts) {
    const std::string topic = std::string("/bad/") + port.name;
    exports += (exports.empty() ? "" : ", ") + topic;
    qos += "    " + topic + ": {reliability: reliable, depth: 200}\n";
    inputs += (inputs.empty() ? "" : ", ") + std::string(port.name) + ": " + topic;
  }
  auto graph = test::build_test_graph(dir, "dds:\n  export: [" + exports + "]\n  qos:\n" + qos +
                                               "components:\n  sink: {type: test.boolean_types_sink, params: "
                                               "{path: " +
                                               received + "}, inputs: {" + inputs + "}}\n");
  ASSERT_EQ(graph->bridged_topics.size(), std::size(kPorts));
  StopControl stop;
  RunSummary summary;
  ::testing::internal::CaptureStderr();
  std::thread runner(
      [&] { summary = run_graph(*graph, stop, ExecutionLimits{std::chrono::seconds(120)}, false); });

  DdsParticipant peer(Discovery::localhost, dds_domain_from_environment(), "test/raw_peer");
  std::map<std::string, double> delivery_s;
  for (const Port& port : kPorts) {
    const auto& type = *msgs::find_message_type(port.type);
    auto* writer = raw_writer(peer, std::string("/bad/") + port.name, type);
    ASSERT_TRUE(wait_for_match(writer, std::chrono::seconds(10))) << port.name;
    const Bytes valid = valid_bytes(type);
    for (Bytes bad : malformed_variants(type, valid))
      writer->write(&bad, eprosima::fastrtps::rtps::c_InstanceHandle_Unknown);
    Bytes good = valid;
    const auto sent = std::chrono::steady_clock::now();
    writer->write(&good, eprosima::fastrtps::rtps::c_InstanceHandle_Unknown);
    const std::string expected = std::string(port.name) + " 1";
    while (test::read_file(received).find(expected) == std::string::npos &&
           std::chrono::steady_clock::now() - sent < std::chrono::seconds(5)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    delivery_s[port.name] = std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
  }
  stop.request("test done", Ending::finished);
  runner.join();
  const std::string log = ::testing::internal::GetCapturedStderr();

  for (const auto& row : summary.dds) {
    SCOPED_TRACE(row.topic);
    EXPECT_EQ(row.rejected, 100u);
    EXPECT_EQ(row.received, 1u);
    EXPECT_LT(delivery_s[row.topic.substr(5)], 1.0) << "the valid sample after the malformed ones";
    EXPECT_LE(count_lines_with(log, "on " + row.topic + ","), 4) << log;
  }
  EXPECT_THAT(log, HasSubstr("boolean byte 2 (must be 0 or 1)"));
  EXPECT_THAT(log, HasSubstr("elements of"));
}

TEST(MalformedSamples, TopicEchoDropsThemAndPrintsTheNextValidOne) {
  test::isolate_dds_domain();
  const auto& type = *msgs::find_message_type("sensor_msgs/msg/RegionOfInterest");
  auto echo = std::async(std::launch::async, [] {
    return test::run_canopy({"topic", "echo", "/bad/roi", "sensor_msgs/msg/RegionOfInterest", "--count", "1"},
                            -1, 30);
  });
  DdsParticipant peer(Discovery::localhost, dds_domain_from_environment(), "test/raw_peer");
  auto* writer = raw_writer(peer, "/bad/roi", type);
  ASSERT_TRUE(wait_for_match(writer, std::chrono::seconds(10)));
  // The writer has matched the reader; a best-effort reader drops what comes before it
  // has matched the writer in turn.
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const Bytes valid = valid_bytes(type);
  for (Bytes bad : malformed_variants(type, valid)) {
    writer->write(&bad, eprosima::fastrtps::rtps::c_InstanceHandle_Unknown);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));  // the echo reader is best effort
  }
  Bytes good = valid;
  const auto sent = std::chrono::steady_clock::now();
  writer->write(&good, eprosima::fastrtps::rtps::c_InstanceHandle_Unknown);
  const auto result = echo.get();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();

  EXPECT_EQ(result.exit_code, 0) << result.err;
  auto expected = type.create();
  type.fill_test_pattern(expected.get(), 11);
  EXPECT_THAT(result.out, HasSubstr(type.to_yaml(expected.get(), 32)));
  EXPECT_LT(seconds, 1.0);
  EXPECT_THAT(result.err, HasSubstr("(100 dropped so far)"));
  EXPECT_LE(count_lines_with(result.err, "dropped a"), 4) << result.err;
}

}  // namespace
}  // namespace canopy::detail
