#include "canopy/rig/euroc_calibration.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "test_support.hpp"

namespace canopy::rig {
namespace {

using ::testing::HasSubstr;

// EuRoC's layout and key names (V1_01's cam0 and imu0, shortened).
constexpr const char* kIdentityData = "[1, 0, 0, 0.1,  0, 1, 0, 0.2,  0, 0, 1, 0.3,  0, 0, 0, 1]";

std::string camera_yaml(const std::string& data) {
  return "%YAML:1.0\nsensor_type: camera\ncomment: VI-Sensor cam0 (MT9M034)\nT_BS:\n  cols: 4\n  rows: 4\n"
         "  data: " +
         data +
         "\nrate_hz: 20\nresolution: [752, 480]\ncamera_model: pinhole\n"
         "intrinsics: [458.654, 457.296, 367.215, 248.375]\ndistortion_model: radial-tangential\n"
         "distortion_coefficients: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]\n";
}

std::string imu_yaml() {
  return std::string("%YAML:1.0\nsensor_type: imu\nT_BS:\n  cols: 4\n  rows: 4\n  data: ") + kIdentityData +
         "\nrate_hz: 200\ngyroscope_noise_density: 1.6968e-04\ngyroscope_random_walk: 1.9393e-05\n"
         "accelerometer_noise_density: 2.0000e-3\naccelerometer_random_walk: 3.0000e-3\n";
}

// A mav0/ folder with the given cam1 sensor.yaml.
std::string mav0_with(const test::TempDir& dir, const std::string& cam1) {
  for (const char* sensor : {"cam0", "cam1", "imu0"})
    std::filesystem::create_directories(dir.path() / sensor);
  dir.write("cam0/sensor.yaml", camera_yaml(kIdentityData));
  dir.write("cam1/sensor.yaml", cam1);
  dir.write("imu0/sensor.yaml", imu_yaml());
  return dir.path().string();
}

std::string error_of(const std::string& mav0) {
  try {
    read_euroc_calibration(mav0);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(EurocCalibration, ReadsEurocsSensorFiles) {
  test::TempDir dir;
  const EurocCalibration c = read_euroc_calibration(mav0_with(dir, camera_yaml(kIdentityData)));
  EXPECT_EQ(c.cam1.width, 752);
  EXPECT_DOUBLE_EQ(c.cam1.fx, 458.654);
  EXPECT_DOUBLE_EQ(c.cam1.distortion[3], 1.76187114e-05);
  EXPECT_TRUE(c.cam1.T_BS.translation().isApprox(Eigen::Vector3d(0.1, 0.2, 0.3)));
  EXPECT_DOUBLE_EQ(c.imu.rate_hz, 200);
  EXPECT_DOUBLE_EQ(c.imu.accel_random_walk, 3e-3);
}

// A transform that is not one, or not 4×4, is named with its file, line and key.
TEST(EurocCalibration, ABadTransformIsNamedWithItsLine) {
  test::TempDir dir;
  const std::string sheared = "[1, 0.5, 0, 0,  0, 1, 0, 0,  0, 0, 1, 0,  0, 0, 0, 1]";
  EXPECT_THAT(
      error_of(mav0_with(dir, camera_yaml(sheared))),
      HasSubstr("cam1/sensor.yaml:7:9: T_BS.data: the upper-left 3×3 block must be a rotation matrix"));
  EXPECT_THAT(error_of(mav0_with(dir, camera_yaml("[1, 0, 0, 0]"))),
              HasSubstr("cam1/sensor.yaml:7:9: T_BS.data: must be a list of 16 numbers, like [0, 0,"));
  const std::string bottom = "[1, 0, 0, 0,  0, 1, 0, 0,  0, 0, 1, 0,  0, 0, 1, 1]";
  EXPECT_THAT(error_of(mav0_with(dir, camera_yaml(bottom))),
              HasSubstr("cam1/sensor.yaml:7:9: T_BS.data: the last row must be 0, 0, 0, 1"));
}

TEST(EurocCalibration, NamesTheMissingOrWrongKey) {
  test::TempDir dir;
  EXPECT_THAT(error_of(mav0_with(dir, "%YAML:1.0\ncamera_model: pinhole\n")),
              HasSubstr("cam1/sensor.yaml:2:1: distortion_model: missing"));
  std::string fisheye = camera_yaml(kIdentityData);
  fisheye.replace(fisheye.find("radial-tangential"), 17, "equidistant");
  EXPECT_THAT(error_of(mav0_with(dir, fisheye)),
              HasSubstr("distortion_model: must be 'radial-tangential', got 'equidistant'"));
  EXPECT_THAT(error_of((dir.path() / "nowhere").string()),
              HasSubstr("nowhere/cam0/sensor.yaml: cannot open (is this an EuRoC mav0/ folder?)"));
}

}  // namespace
}  // namespace canopy::rig
