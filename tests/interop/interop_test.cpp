// Canopy and Cyclone DDS (an independent implementation) exchange ROS 2 messages
// over UDP on loopback: Cyclone checks every field of what Canopy publishes, and
// `canopy topic echo` prints what Cyclone publishes.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <thread>

#include "test_support.hpp"

namespace canopy {
namespace {

using ::testing::HasSubstr;

const std::vector<std::pair<std::string, std::string>> kCycloneEnv = {
    {"CYCLONEDDS_URI", std::string("file://") + CYCLONE_CONFIG}};

std::string numbers(int n, const std::function<double(int)>& value) {
  std::string out = "[";
  for (int i = 0; i < n; ++i) {
    char text[32];
    std::snprintf(text, sizeof text, "%.17g", value(i));
    out += (i ? ", " : "") + std::string(text);
  }
  return out + "]";
}

TEST(Interop, CycloneReceivesImuAndOdometryFromCanopy) {
  test::ProcessResult peer;
  std::thread peer_thread([&] {
    peer = test::run_program(CYCLONE_PEER, {"expect-imu-odom", "25"}, kCycloneEnv, 40);
  });
  const std::string imu =
      "{header: {stamp: {sec: 12, nanosec: 345}, frame_id: imu_link}, orientation: {x: 0.1, y: 0.2, z: 0.3, "
      "w: 0.9}, "
      "orientation_covariance: " +
      numbers(9, [](int i) { return i + 0.5; }) +
      ", angular_velocity: {x: 1, y: 2, z: 3}, angular_velocity_covariance: " +
      numbers(9, [](int i) { return 10 + i; }) +
      ", linear_acceleration: {x: 4, y: 5, z: 6}, linear_acceleration_covariance: " +
      numbers(9, [](int i) { return 20 + i; }) + "}";
  const std::string odometry =
      "{header: {stamp: {sec: 7, nanosec: 8}, frame_id: world}, child_frame_id: body, "
      "pose: {pose: {position: {x: 1.5, y: -2.5, z: 3.25}, orientation: {x: 0, y: 0, z: 0.6, w: 0.8}}, "
      "covariance: " +
      numbers(36, [](int i) { return i * 0.25; }) +
      "}, twist: {twist: {linear: {x: 0.1, y: 0.2, z: 0.3}, angular: {x: -1, y: -2, z: -3}}, covariance: " +
      numbers(36, [](int i) { return -i; }) + "}}";
  test::ProcessResult odom_pub;
  std::thread odom_thread([&] {
    odom_pub = test::run_canopy(
        {"topic", "pub", "/odom", "nav_msgs/msg/Odometry", odometry, "--rate", "10", "--count", "60"}, -1,
        40);
  });
  const auto imu_pub = test::run_canopy(
      {"topic", "pub", "/imu", "sensor_msgs/msg/Imu", imu, "--rate", "10", "--count", "60"}, -1, 40);
  odom_thread.join();
  peer_thread.join();
  EXPECT_EQ(imu_pub.exit_code, 0) << imu_pub.err;
  EXPECT_EQ(odom_pub.exit_code, 0) << odom_pub.err;
  EXPECT_EQ(peer.exit_code, 0) << peer.out << peer.err;
  EXPECT_THAT(peer.out, HasSubstr("imu received"));
  EXPECT_THAT(peer.out, HasSubstr("odom received"));
  EXPECT_THAT(peer.out, HasSubstr("0 mismatches"));
}

TEST(Interop, CanopyEchoesStringFromCyclone) {
  test::ProcessResult echo;
  std::thread echo_thread([&] {
    // No type given: it is found from Cyclone's announced type name.
    echo = test::run_canopy({"topic", "echo", "/chatter", "--count", "1", "--wait", "20"}, -1, 40);
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto peer =
      test::run_program(CYCLONE_PEER, {"publish-string", "hello from cyclone", "80"}, kCycloneEnv, 40);
  echo_thread.join();
  EXPECT_EQ(peer.exit_code, 0) << peer.out;
  EXPECT_EQ(echo.exit_code, 0) << echo.err;
  EXPECT_EQ(echo.out, "data: \"hello from cyclone\"\n---\n");
}

TEST(Interop, CanopyEchoesImuFromCyclone) {
  test::ProcessResult echo;
  std::thread echo_thread([&] {
    echo = test::run_canopy({"topic", "echo", "/cyclone_imu", "sensor_msgs/msg/Imu", "--count", "1"}, -1, 40);
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto peer = test::run_program(CYCLONE_PEER, {"publish-imu", "80"}, kCycloneEnv, 40);
  echo_thread.join();
  EXPECT_EQ(echo.exit_code, 0) << echo.err;
  EXPECT_THAT(echo.out, HasSubstr("frame_id: \"imu_link\""));
  EXPECT_THAT(echo.out, HasSubstr("orientation_covariance: [0.5, 1.5, 2.5, 3.5, 4.5, 5.5, 6.5, 7.5, 8.5]"));
  EXPECT_THAT(echo.out, HasSubstr("linear_acceleration:\n  x: 4.0\n  y: 5.0\n  z: 6.0\n"));
}

}  // namespace
}  // namespace canopy
