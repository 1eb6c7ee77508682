#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "canopy/msgs/eigen.hpp"
#include "canopy/msgs/image_view.hpp"
#include "canopy/msgs/stamp.hpp"

namespace canopy::msgs {
namespace {

// Stamps convert both ways, negative times keeping nanosec in [0, 1e9).
TEST(Stamp, RoundTrip) {
  for (const std::int64_t ns : {0LL, 1LL, 1'500'000'000LL, -1LL, -2'500'000'000LL}) {
    const auto msg = to_msg(Time{ns});
    EXPECT_LT(msg.nanosec(), 1'000'000'000u);
    EXPECT_EQ(from_msg(msg), Time{ns});
  }
  EXPECT_EQ(to_msg(Time{-1}).sec(), -1);
  EXPECT_EQ(to_msg(Time{-1}).nanosec(), 999'999'999u);
}

TEST(Eigen, PoseRoundTrip) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  t.translation() = Eigen::Vector3d(1, -2, 0.5);
  const Eigen::Isometry3d back = to_eigen(to_pose(t));
  EXPECT_TRUE(back.isApprox(t, 1e-12));
  EXPECT_TRUE(to_eigen(to_transform(t)).isApprox(t, 1e-12));
  EXPECT_EQ(to_eigen(to_vector3(Eigen::Vector3d(1, 2, 3))), Eigen::Vector3d(1, 2, 3));
}

TEST(ImageView, ChecksAndIndexesRows) {
  sensor_msgs::msg::Image image;
  image.encoding("32FC1");
  image.width(3);
  image.height(2);
  image.step(16);  // padded rows
  image.data().resize(32);
  reinterpret_cast<float*>(image.data().data() + 16)[2] = 4.5f;
  const ImageView<float> view(image, "32FC1");
  EXPECT_EQ(view.at(1, 2), 4.5f);
  EXPECT_EQ(view.row(1).size(), 3u);
  EXPECT_THROW(ImageView<float>(image, "mono8"), std::invalid_argument);
  image.data().resize(31);
  EXPECT_THAT([&] { ImageView<float> bad(image, "32FC1"); }, ::testing::Throws<std::invalid_argument>());
  EXPECT_EQ(bytes_per_pixel("rgb8"), 3u);
  EXPECT_FALSE(bytes_per_pixel("weird").has_value());
}

}  // namespace
}  // namespace canopy::msgs
