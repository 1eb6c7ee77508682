// The DDS transport: bridge validation, multi-process launch, topic tools, and a
// check that the default (localhost) configuration opens only loopback sockets.
#include <dirent.h>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fstream>
#include <sstream>
#include <thread>

#include "canopy/msgs/all.hpp"
#include "dds/participant.hpp"
#include "host.hpp"
#include "test_support.hpp"

namespace canopy::detail {
namespace {

using ::testing::ContainsRegex;
using ::testing::HasSubstr;

sensor_msgs::msg::Image mono_image(std::uint32_t step, std::size_t bytes) {
  sensor_msgs::msg::Image image;
  image.encoding("mono8");
  image.width(2);
  image.height(2);
  image.step(step);
  image.data().resize(bytes);
  return image;
}

// Samples arriving from DDS are validated; bad ones are dropped and counted, never delivered.
TEST(DdsBridge, DropsInvalidSamples) {
  test::isolate_dds_domain();
  test::TempDir dir;
  auto graph = test::build_test_graph(dir,
                                      "dds:\n  export: [/numbers, /images]\n"
                                      "  qos: {/images: {reliability: reliable}}\n"
                                      "components:\n"
                                      "  rec: {type: example.recorder, params: {path: " +
                                          (dir.path() / "out.csv").string() +
                                          "}, inputs: {in: /numbers}}\n"
                                          "  images: {type: test.image_sink, inputs: {in: /images}}\n");
  ASSERT_EQ(graph->bridged_topics.size(), 2u);
  EXPECT_TRUE(graph->bridged_topics[0].incoming);
  StopControl stop;
  RunSummary summary;
  std::thread runner(
      [&] { summary = run_graph(*graph, stop, ExecutionLimits{std::chrono::seconds(30)}, false); });

  DdsParticipant peer(Discovery::localhost, dds_domain_from_environment(), "test/peer");
  auto* numbers =
      peer.create_writer("/numbers", *msgs::find_message_type("canopy_msgs/msg/ScalarStamped"), {});
  auto* images = peer.create_writer("/images", *msgs::find_message_type("sensor_msgs/msg/Image"), {});
  ASSERT_TRUE(wait_for_match(numbers, std::chrono::seconds(10)));
  ASSERT_TRUE(wait_for_match(images, std::chrono::seconds(10)));
  for (const double value : {1.0, 2.0, std::nan(""), 3.0, std::nan("")}) {
    canopy_msgs::msg::ScalarStamped sample;
    sample.value(value);
    numbers->write(&sample, eprosima::fastrtps::rtps::c_InstanceHandle_Unknown);
  }
  for (auto image : {mono_image(2, 4), mono_image(2, 3), mono_image(1, 2)}) {
    images->write(&image, eprosima::fastrtps::rtps::c_InstanceHandle_Unknown);
  }
  numbers->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0));
  images->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  stop.request("test done", Ending::finished);
  runner.join();

  ASSERT_EQ(summary.dds.size(), 2u);
  for (const auto& row : summary.dds) {
    if (row.topic == "/numbers") {
      EXPECT_EQ(row.received, 3u);
      EXPECT_EQ(row.rejected, 2u);
    } else {
      EXPECT_EQ(row.received, 1u);
      EXPECT_EQ(row.rejected, 2u);
    }
  }
  graph.reset();
  EXPECT_EQ(dir.read("out.csv"), "stamp_ns,value\n0,1\n0,2\n0,3\n");
}

// QoS defaults follow ROS 2; submap snapshots stay available to late subscribers.
TEST(DdsSettings, DefaultQosByType) {
  const TopicQos imu = default_qos_for_type("sensor_msgs/msg/Imu");
  EXPECT_EQ(imu.reliability, Reliability::best_effort);
  EXPECT_EQ(imu.depth, 5u);
  const TopicQos text = default_qos_for_type("std_msgs/msg/String");
  EXPECT_EQ(text.reliability, Reliability::reliable);
  EXPECT_EQ(text.depth, 10u);
  EXPECT_EQ(text.durability, Durability::volatile_);
  const TopicQos submap = default_qos_for_type("canopy_msgs/msg/Submap");
  EXPECT_EQ(submap.durability, Durability::transient_local);
  EXPECT_EQ(submap.depth, 100u);
  DdsSettings settings;
  settings.qos["/imu"] = TopicQosOverride{std::nullopt, 2, std::nullopt};
  EXPECT_EQ(settings.qos_for("/imu", "sensor_msgs/msg/Imu").depth, 2u);
  EXPECT_EQ(settings.qos_for("/imu", "sensor_msgs/msg/Imu").reliability, Reliability::best_effort);  // kept
}

// ROS 2's /tf_static convention: latched, so that a process started later still gets the mounts.
TEST(DdsSettings, StaticTransformsAreLatched) {
  const DdsSettings settings;
  const TopicQos mounts = settings.qos_for("/tf_static", "tf2_msgs/msg/TFMessage");
  EXPECT_EQ(mounts.durability, Durability::transient_local);
  EXPECT_EQ(mounts.reliability, Reliability::reliable);
  EXPECT_EQ(settings.qos_for("/tf", "tf2_msgs/msg/TFMessage").durability, Durability::volatile_);
}

// A graph type that cannot go over DDS is refused before anything runs.
TEST(DdsBridge, CrossProcessTopicsNeedCatalogTypes) {
  test::TempDir dir;
  const auto errors = test::build_errors(dir, R"(components:
  src: {type: example.signal, process: a, outputs: {out: /raw}}
  text: {type: test.text_sink, process: b, inputs: {in: /raw}}
)");
  // (the type mismatch is reported too; the catalog check names the topic)
  EXPECT_THAT(errors, HasSubstr("topic /raw"));
  const auto exported = test::build_errors(dir,
                                           "dds: {export: [/nowhere]}\ncomponents:\n"
                                           "  src: {type: example.signal, outputs: {out: /raw}}\n");
  EXPECT_THAT(exported, HasSubstr("dds.export names topic /nowhere, which no port is bound to"));
}

const char* kTwoProcessGraph = R"(clock: system
dds: {qos: {/raw: {depth: 100}, /smooth: {depth: 100}}}
components:
  src: {type: example.signal, process: a, params: {rate_hz: 50}, outputs: {out: /raw}}
  avg: {type: example.moving_average, process: b, inputs: {in: /raw}, outputs: {out: /smooth}}
  rec: {type: example.recorder, process: a, inputs: {in: /smooth}}
)";

// Messages go a -> b -> a; every process's output is prefixed with its name.
TEST(Launch, PassesMessagesBothWays) {
  test::TempDir dir;
  const auto graph = dir.write("two.yaml", kTwoProcessGraph);
  const auto r = test::run_canopy({"launch", graph, "--duration", "3"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("[a] stamp_ns,value\n"));
  const auto lines = std::count(r.out.begin(), r.out.end(), '\n');
  EXPECT_GE(lines, 60) << r.out;  // ~150 expected at 50 Hz; slack for discovery and a loaded machine
  EXPECT_THAT(r.err, HasSubstr("[launch] started process 'a'"));
  EXPECT_THAT(r.err, HasSubstr("[b]   dds in  /raw: "));
  EXPECT_THAT(r.err, HasSubstr("[a]   dds in  /smooth: "));
  // The same file runs in one process too, with no DDS at all.
  const auto single = test::run_canopy({"run", graph, "--duration", "1"});
  EXPECT_EQ(single.exit_code, 0) << single.err;
  EXPECT_THAT(single.err, ::testing::Not(HasSubstr("dds ")));
}

// The shipped two-process example runs both ways.
TEST(Launch, ShippedTwoProcessExample) {
  const std::string graph = std::string(CANOPY_SOURCE_DIR) + "/launch/signal_two_process.yaml";
  const auto launched = test::run_canopy({"launch", graph, "--duration", "2"});
  EXPECT_EQ(launched.exit_code, 0) << launched.err;
  EXPECT_GE(std::count(launched.out.begin(), launched.out.end(), '\n'), 30);
  EXPECT_THAT(launched.err, HasSubstr("[filter]   dds in  /signal/raw: "));
  const auto single = test::run_canopy({"run", graph, "--duration", "1"});
  EXPECT_EQ(single.exit_code, 0) << single.err;
  EXPECT_THAT(single.err, HasSubstr("dds out /signal/smooth: "));  // exported
}

// A process that dies is reported by name, and the others are stopped cleanly.
TEST(Launch, ReportsAKilledProcess) {
  test::TempDir dir;
  const auto graph = dir.write("kill.yaml", R"(clock: system
components:
  src: {type: example.signal, process: a, params: {rate_hz: 100}, outputs: {out: /raw}}
  victim: {type: test.kill_self, process: b, params: {count: 20}, inputs: {in: /raw}}
)");
  const auto r = test::run_canopy({"launch", graph}, -1, 30);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("[launch] process 'b' exited with code 137"));
  EXPECT_THAT(r.err, HasSubstr("[launch] process 'b' ended; stopping the other processes"));
  EXPECT_THAT(r.err, ContainsRegex("\\[launch\\] process 'a' exited with code (0|130)"));
  EXPECT_THAT(r.err, HasSubstr("[launch] failed: process 'b' exited with code 137"));
}

TEST(Launch, RefusesLockstepAcrossProcesses) {
  test::TempDir dir;
  const auto graph = dir.write("lockstep.yaml", R"(clock: sim
executor: lockstep
components:
  src: {type: example.signal, owns_clock: true, process: a, outputs: {out: /raw}}
  avg: {type: example.moving_average, process: b, inputs: {in: /raw}}
)");
  const auto r = test::run_canopy({"launch", graph});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, HasSubstr("executor: lockstep cannot span processes"));
}

// The sockets a `canopy run` with DDS opens, as "address:port" from /proc/net/udp*.
std::vector<std::string> udp_sockets_of(int pid, bool ipv6) {
  std::set<std::string> inodes;
  const std::string fd_dir = "/proc/" + std::to_string(pid) + "/fd";
  if (DIR* dir = opendir(fd_dir.c_str())) {
    while (const dirent* entry = readdir(dir)) {
      char target[256] = {};
      const std::string link = fd_dir + "/" + entry->d_name;
      if (readlink(link.c_str(), target, sizeof target - 1) > 0 &&
          std::string(target).starts_with("socket:[")) {
        inodes.insert(std::string(target).substr(8, std::string(target).size() - 9));
      }
    }
    closedir(dir);
  }
  std::vector<std::string> sockets;
  std::ifstream table(ipv6 ? "/proc/net/udp6" : "/proc/net/udp");
  std::string line;
  std::getline(table, line);
  while (std::getline(table, line)) {
    std::istringstream fields(line);
    std::string slot, local, remote, state, queues, timer, retransmits, uid, timeout, inode;
    fields >> slot >> local >> remote >> state >> queues >> timer >> retransmits >> uid >> timeout >> inode;
    if (inodes.contains(inode)) sockets.push_back(local);
  }
  return sockets;
}

// With the default discovery range every UDP socket is bound to 127.0.0.1, and
// none is IPv6: nothing can be sent beyond loopback.
TEST(Discovery, LocalhostOpensOnlyLoopbackSockets) {
  test::TempDir dir;
  const auto graph = dir.write("export.yaml",
                               "dds: {export: [/raw]}\ncomponents:\n"
                               "  src: {type: example.signal, outputs: {out: /raw}}\n");
  std::vector<std::string> v4, v6;
  const auto r = test::run_canopy({"run", graph}, /*interrupt_after_s=*/2.0, 30, [&](int pid) {
    v4 = udp_sockets_of(pid, false);
    v6 = udp_sockets_of(pid, true);
  });
  EXPECT_EQ(r.exit_code, 130) << r.err;
  ASSERT_FALSE(v4.empty()) << "the DDS participant should have opened UDP sockets";
  for (const auto& socket : v4) EXPECT_TRUE(socket.starts_with("0100007F:")) << socket;  // 127.0.0.1
  EXPECT_TRUE(v6.empty());
}

// `canopy topic pub` reaches `canopy topic echo`, and `topic list` sees the topic.
TEST(TopicTools, PubEchoList) {
  test::ProcessResult echo, list;
  std::thread echo_thread([&] {
    echo = test::run_canopy({"topic", "echo", "/chatter", "std_msgs/msg/String", "--count", "2"}, -1, 30);
  });
  std::thread list_thread([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    list = test::run_canopy({"topic", "list", "--wait", "4"}, -1, 30);
  });
  const auto pub = test::run_canopy(
      {"topic", "pub", "/chatter", "std_msgs/msg/String", "data: hello", "--rate", "10", "--count", "50"}, -1,
      30);
  echo_thread.join();
  list_thread.join();
  EXPECT_EQ(pub.exit_code, 0) << pub.err;
  EXPECT_EQ(echo.exit_code, 0) << echo.err;
  EXPECT_EQ(echo.out, "data: \"hello\"\n---\ndata: \"hello\"\n---\n");
  EXPECT_THAT(list.out, HasSubstr("/chatter [std_msgs/msg/String] 1 publisher"));
}

TEST(TopicTools, ClearErrors) {
  const auto unknown =
      test::run_canopy({"topic", "pub", "/x", "std_msgs/msg/Strin", "data: 1", "--count", "1"});
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_THAT(unknown.err,
              HasSubstr("unknown message type 'std_msgs/msg/Strin'; catalog types: std_msgs/msg/String"));
  const auto bad_field =
      test::run_canopy({"topic", "pub", "/x", "sensor_msgs/msg/Imu", "{angular: 1}", "--count", "1"});
  EXPECT_EQ(bad_field.exit_code, 2);
  EXPECT_THAT(bad_field.err, HasSubstr("unknown field 'angular' of sensor_msgs/msg/Imu"));
  const auto nobody = test::run_canopy({"topic", "echo", "/silence", "--wait", "0.5"});
  EXPECT_EQ(nobody.exit_code, 1);
  EXPECT_THAT(nobody.err, HasSubstr("no publisher of /silence was seen within 500 ms"));
}

}  // namespace
}  // namespace canopy::detail
