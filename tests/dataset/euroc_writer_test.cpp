// A recording written in EuRoC's layout reads back the same: calibration, frames, IMU and
// ground truth, and its rectification is the identity (the images were rectified).
#include "canopy/dataset/euroc_writer.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"

namespace canopy::dataset {
namespace {

TEST(EurocWriter, WritesWhatTheReaderAndRectifierReadBack) {
  test::TempDir dir;
  EurocRecording recording;
  // fx = fy, as every rectified pair (OpenCV's stereoRectify gives both axes one focal length).
  recording.camera = {64, 48, 40.0, 40.0, 31.5, 23.5, 0.095, Eigen::Isometry3d::Identity()};
  recording.camera.T_SC1.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  recording.camera.T_SC1.translation() = Eigen::Vector3d(0.1, 0.0475, 0);
  recording.imu.rate_hz = 200;
  recording.imu.gyro_noise_density = 1.6968e-4;
  recording.imu.gyro_random_walk = 1.9393e-5;
  recording.imu.accel_noise_density = 2e-3;
  recording.imu.accel_random_walk = 3e-3;
  std::vector<std::uint8_t> left(64 * 48), right(64 * 48);
  for (std::size_t i = 0; i < left.size(); ++i) {
    left[i] = static_cast<std::uint8_t>((i * 7) % 251);
    right[i] = static_cast<std::uint8_t>((i * 13) % 241);
  }
  {
    EurocWriter writer(dir.path().string(), recording);
    for (int k = 0; k < 10; ++k)
      writer.write_imu(k * 5'000'000, Eigen::Vector3d(0.01 * k, 0, 0), Eigen::Vector3d(0, 0, 9.81));
    writer.write_frame(20'000'000, left.data(), right.data(), 64);
    writer.write_frame(86'666'667, left.data(), right.data(), 64);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(1, 2, 3);
    writer.write_ground_truth(20'000'000, T, Eigen::Vector3d(0.5, 0, 0));
    writer.flush();
  }
  const EurocSequence seq = read_euroc((dir.path() / "mav0").string());
  ASSERT_EQ(seq.frames.size(), 2u);
  EXPECT_EQ(seq.frames[1].stamp_ns, 86'666'667);
  ASSERT_EQ(seq.imu.size(), 10u);
  EXPECT_NEAR(seq.imu[9].angular_velocity.x(), 0.09, 1e-15);
  ASSERT_EQ(seq.ground_truth.size(), 1u);
  EXPECT_EQ(seq.ground_truth[0].position, Eigen::Vector3d(1, 2, 3));
  EXPECT_TRUE(std::isnan(seq.ground_truth[0].gyro_bias.x()));  // unknown to the recorder
  EXPECT_NEAR(seq.calibration.imu.accel_random_walk, 3e-3, 1e-15);

  const rig::StereoRectifier rectifier(seq.calibration);
  const rig::RectifiedStereo& r = rectifier.rectified();
  EXPECT_NEAR(r.fx, 40.0, 1e-6);
  EXPECT_NEAR(r.cy, 23.5, 1e-6);
  EXPECT_NEAR(r.baseline_m, 0.095, 1e-9);
  EXPECT_LT((r.T_SC1.matrix() - recording.camera.T_SC1.matrix()).norm(), 1e-9);
  const auto read_left = load_mono8(seq.frames[0].left_path, 64, 48);
  EXPECT_EQ(read_left, left);
  std::vector<std::uint8_t> out_left(left.size()), out_right(right.size());
  rectifier.rectify(read_left.data(), load_mono8(seq.frames[0].right_path, 64, 48).data(), out_left.data(),
                    out_right.data());
  EXPECT_EQ(out_left, left);
  EXPECT_EQ(out_right, right);
}

TEST(EurocWriter, SaysWhereItCannotWrite) {
  test::TempDir dir;
  const std::string file = dir.write("occupied", "a file, not a folder");
  EXPECT_THROW(EurocWriter(file, EurocRecording{}), std::runtime_error);
}

}  // namespace
}  // namespace canopy::dataset
