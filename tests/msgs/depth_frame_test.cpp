#include "canopy/msgs/depth_frame.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "canopy/msgs/stereo_frame.hpp"

namespace canopy::msgs {
namespace {

sensor_msgs::msg::CameraInfo camera() {
  return rectified_camera_info({4, 3, 190, 191, 1.5, 1.0, 0.1}, 1, Time{7});
}

TEST(DepthFrame, CarriesTheDepthItsCameraAndRange) {
  const std::vector<float> depth(12, 2.5f);
  const auto frame = depth_frame(depth, camera(), 6.5);
  EXPECT_EQ(frame.header().frame_id(), "C1");
  EXPECT_EQ(frame.depth().encoding(), "32FC1");
  EXPECT_EQ(frame.depth().step(), 16u);
  EXPECT_EQ(frame.depth().data().size(), 48u);
  EXPECT_EQ(frame.max_range_m(), 6.5);
  std::string error;
  const PinholeIntrinsics c = depth_intrinsics(frame, &error);
  EXPECT_EQ(error, "");
  EXPECT_EQ(c.width, 4);
  EXPECT_EQ(c.height, 3);
  EXPECT_EQ(c.fx, 190);
  EXPECT_EQ(c.fy, 191);
  EXPECT_EQ(c.cx, 1.5);
  EXPECT_EQ(c.cy, 1.0);
}

TEST(DepthFrame, UnusableCamerasAreNamed) {
  auto frame = depth_frame(std::vector<float>(12, 1.0f), camera(), 6.5);
  std::string error;
  frame.info().k()[0] = 0;
  depth_intrinsics(frame, &error);
  EXPECT_THAT(error, ::testing::HasSubstr("info.k gives fx 0"));
  frame = depth_frame(std::vector<float>(12, 1.0f), camera(), 6.5);
  frame.info().width(8);
  depth_intrinsics(frame, &error);
  EXPECT_THAT(error, ::testing::HasSubstr("info is 8×3 but the depth image 4×3"));
  frame = depth_frame(std::vector<float>(12, 1.0f), camera(), -1);
  depth_intrinsics(frame, &error);
  EXPECT_THAT(error, ::testing::HasSubstr("max_range_m is -1"));
}

}  // namespace
}  // namespace canopy::msgs
