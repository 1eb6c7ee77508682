// Every catalog type: serialisation round trip, YAML round trip, names, validation.
#include "canopy/msgs/type_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>
#include <fastdds/dds/topic/TopicDataType.hpp>

#include "canopy/msgs/all.hpp"

namespace canopy::msgs {
namespace {

using ::testing::HasSubstr;

class CatalogType : public ::testing::TestWithParam<std::string> {
 protected:
  const MessageTypeSupport& type() const { return *find_message_type(GetParam()); }
};

// Fill every field, serialise to CDR, deserialise, compare.
TEST_P(CatalogType, CdrRoundTrip) {
  const auto& t = type();
  auto original = t.create();
  auto decoded = t.create();
  t.fill_test_pattern(original.get(), 1);
  ASSERT_FALSE(t.equal(original.get(), decoded.get())) << "the test pattern must change the sample";
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> dds(t.make_dds_type());
  EXPECT_EQ(dds->getName(), t.dds_name);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(dds->getSerializedSizeProvider(original.get())());
  ASSERT_TRUE(dds->serialize(original.get(), &payload));
  ASSERT_TRUE(dds->deserialize(&payload, decoded.get()));
  EXPECT_TRUE(t.equal(original.get(), decoded.get()));
}

// What `canopy topic echo` prints, `canopy topic pub` reads back to the same sample.
TEST_P(CatalogType, YamlRoundTrip) {
  const auto& t = type();
  auto original = t.create();
  auto parsed = t.create();
  t.fill_test_pattern(original.get(), 7);
  const std::string yaml = t.to_yaml(original.get(), 0);
  t.from_yaml(YAML::Load(yaml), parsed.get());
  EXPECT_TRUE(t.equal(original.get(), parsed.get())) << yaml;
}

TEST_P(CatalogType, NamesFollowRos2) {
  const auto& t = type();
  const auto slash = t.name.find('/');
  const auto last = t.name.rfind('/');
  EXPECT_EQ(t.name.substr(slash, last - slash + 1), "/msg/");
  EXPECT_EQ(t.dds_name, t.name.substr(0, slash) + "::msg::dds_::" + t.name.substr(last + 1) + "_");
  EXPECT_EQ(find_message_type(t.dds_name), &t);
}

INSTANTIATE_TEST_SUITE_P(Catalog, CatalogType, ::testing::ValuesIn(catalog_names()), [](const auto& info) {
  std::string name = info.param;
  std::replace(name.begin(), name.end(), '/', '_');
  return name;
});

TEST(Catalog, HasTheDesignsTypes) {
  for (const char* name :
       {"builtin_interfaces/msg/Time", "std_msgs/msg/String", "sensor_msgs/msg/Imu",
        "sensor_msgs/msg/PointCloud2", "nav_msgs/msg/Odometry", "rosgraph_msgs/msg/Clock",
        "tf2_msgs/msg/TFMessage", "visualization_msgs/msg/MarkerArray", "octomap_msgs/msg/Octomap",
        "canopy_msgs/msg/StereoFrame", "canopy_msgs/msg/EstimatorUpdate", "canopy_msgs/msg/Submap",
        "canopy_msgs/msg/SubmapPoses", "canopy_msgs/msg/Trajectory", "canopy_msgs/msg/ReferenceUpdate",
        "canopy_msgs/msg/AttitudeThrust", "canopy_msgs/msg/MissionStatus"}) {
    EXPECT_NE(find_message_type(name), nullptr) << name;
  }
  EXPECT_EQ(find_message_type("sensor_msgs/Imu"), find_message_type("sensor_msgs/msg/Imu"));
  EXPECT_EQ(find_message_type("nope/msg/Nope"), nullptr);
}

TEST(MessageTraits, RosNamesAndHeaderStamps) {
  EXPECT_EQ(MessageTraits<sensor_msgs::msg::Imu>::name(), "sensor_msgs/msg/Imu");
  sensor_msgs::msg::Imu imu;
  imu.header().stamp().sec(3);
  imu.header().stamp().nanosec(5);
  EXPECT_EQ(message_stamp(imu), Time{3'000'000'005});
  EXPECT_FALSE(message_stamp(geometry_msgs::msg::Point{}).has_value());
}

TEST(Yaml, ParsesPartialSamplesAndNamesBadFields) {
  const auto& t = *find_message_type("sensor_msgs/msg/Imu");
  auto sample = t.create();
  t.from_yaml(YAML::Load("{header: {frame_id: imu}, angular_velocity: {z: 0.5}}"), sample.get());
  const auto& imu = *static_cast<const sensor_msgs::msg::Imu*>(sample.get());
  EXPECT_EQ(imu.header().frame_id(), "imu");
  EXPECT_EQ(imu.angular_velocity().z(), 0.5);
  EXPECT_EQ(imu.linear_acceleration().x(), 0.0);
  try {
    t.from_yaml(YAML::Load("{angular_velocity: {w: 1}}"), sample.get());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(
        e.what(),
        HasSubstr("unknown field 'angular_velocity.w' of geometry_msgs/msg/Vector3; fields: x, y, z"));
  }
  try {
    t.from_yaml(YAML::Load("{orientation_covariance: [1, 2]}"), sample.get());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("field 'orientation_covariance': expected exactly 9 elements, got 2"));
  }
  try {
    t.from_yaml(YAML::Load("{header: {stamp: {sec: abc}}}"), sample.get());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("field 'header.stamp.sec': cannot read 'abc'"));
  }
}

TEST(Validate, NanAndImageSizes) {
  const auto& odometry = *find_message_type("nav_msgs/msg/Odometry");
  nav_msgs::msg::Odometry odom;
  EXPECT_EQ(odometry.validate(&odom), "");
  odom.pose().pose().position().y(std::nan(""));
  EXPECT_EQ(odometry.validate(&odom), "field 'pose.pose.position.y' is NaN");

  const auto& stereo = *find_message_type("canopy_msgs/msg/StereoFrame");
  canopy_msgs::msg::StereoFrame frame;
  for (auto* image : {&frame.left(), &frame.right()}) {
    image->encoding("mono8");
    image->width(4);
    image->height(2);
    image->step(4);
    image->data().resize(8);
  }
  EXPECT_EQ(stereo.validate(&frame), "");
  frame.right().data().resize(7);
  EXPECT_EQ(stereo.validate(&frame), "image 'right': data has 7 bytes, step × height = 8");
  frame.right().data().resize(8);
  frame.left().step(3);
  EXPECT_EQ(stereo.validate(&frame), "image 'left': step 3 is less than width 4 × 1 bytes per pixel (mono8)");
}

TEST(Yaml, LongArraysAreCutOnRequest) {
  const auto& t = *find_message_type("sensor_msgs/msg/Image");
  sensor_msgs::msg::Image image;
  image.data().resize(100, 7);
  EXPECT_THAT(t.to_yaml(&image, 3), HasSubstr("data: [7, 7, 7]  # 97 more of 100"));
}

}  // namespace
}  // namespace canopy::msgs
