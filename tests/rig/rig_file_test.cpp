#include "canopy/rig/rig_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "test_support.hpp"

namespace canopy::rig {
namespace {

using ::testing::HasSubstr;

std::string error_of(const std::string& path) {
  try {
    read_rig_file(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

// The forest rig with one line replaced.
std::string forest_rig_with(const test::TempDir& dir, const std::string& line,
                            const std::string& replacement) {
  std::string text = test::read_file(test::forest_rig_file());
  const auto at = text.find(line);
  if (at == std::string::npos) throw std::runtime_error("no line '" + line + "' in the forest rig");
  text.replace(at, line.size(), replacement);
  return dir.write("rig.yaml", text);
}

TEST(RigFile, ReadsTheForestRig) {
  const Rig rig = read_rig_file(test::forest_rig_file());
  EXPECT_EQ(rig.name, "forest_stereo");
  EXPECT_EQ(rig.stereo.width, 320);
  EXPECT_EQ(rig.stereo.height, 240);
  EXPECT_EQ(rig.stereo.focal_px, 190);
  EXPECT_EQ(rig.stereo.baseline_m, 0.095);
  EXPECT_EQ(rig.stereo.rate_hz, 15);
  EXPECT_TRUE(rig.stereo.T_SC1.isApprox(camera_mount({0.10, 0.0475, 0.0}, {0, 0, 0})));
  EXPECT_EQ(rig.imu.rate_hz, 200);
  EXPECT_EQ(rig.imu.accel_noise_density, 2.0e-3);
  EXPECT_EQ(rig.body_radius_m, 0.25);
}

TEST(CameraMount, LooksAlongXAtZeroAnglesAndDownWithPositivePitch) {
  const Eigen::Isometry3d level = camera_mount({0.1, 0, 0}, {0, 0, 0});
  EXPECT_TRUE(level.linear().col(2).isApprox(Eigen::Vector3d::UnitX()));   // optical axis forward
  EXPECT_TRUE(level.linear().col(0).isApprox(-Eigen::Vector3d::UnitY()));  // image x to the right
  EXPECT_TRUE(level.linear().col(1).isApprox(-Eigen::Vector3d::UnitZ()));  // image y down
  const Eigen::Vector3d axis = camera_mount({0.1, 0, 0}, {0, 10, 0}).linear().col(2);
  const double down = 10 * M_PI / 180;
  EXPECT_TRUE(axis.isApprox(Eigen::Vector3d(std::cos(down), 0, -std::sin(down))));
}

TEST(RigFile, AMissingFileSaysWhereRigsLive) {
  EXPECT_THAT(error_of("/nonexistent/rig.yaml"),
              HasSubstr("/nonexistent/rig.yaml: cannot open the rig file"));
  EXPECT_THAT(error_of("/nonexistent/rig.yaml"), HasSubstr("configs/rigs/forest_stereo.yaml"));
}

TEST(RigFile, ErrorsNameFileLineColumnAndKey) {
  const test::TempDir dir;
  std::string path = forest_rig_with(dir, "focal_px: 190", "focal_px: -3");
  EXPECT_THAT(error_of(path),
              ::testing::MatchesRegex(".*rig.yaml:8:13: stereo.focal_px: must be in \\[1, 100000\\], "
                                      "got -3"));
  path = forest_rig_with(dir, "width: 320", "width: 320.5");
  EXPECT_THAT(error_of(path), HasSubstr("rig.yaml:6:10: stereo.width: must be a whole number, got 320.5"));
  path = forest_rig_with(dir, "baseline_m: 0.095", "baseline_m: wide");
  EXPECT_THAT(error_of(path), HasSubstr("rig.yaml:9:15: stereo.baseline_m: must be a number"));
}

TEST(RigFile, ABadThreeVectorIsNamedWithItsLine) {
  const test::TempDir dir;
  std::string path = forest_rig_with(dir, "position_m: [0.10, 0.0475, 0.0]", "position_m: [0.10, 0.0475]");
  EXPECT_THAT(
      error_of(path),
      HasSubstr("rig.yaml:12:17: stereo.mount.position_m: must be a list of 3 numbers, like [0, 0, 0]"));
  path = forest_rig_with(dir, "rpy_deg: [0, 0, 0]", "rpy_deg: [0, .nan, 0]");
  EXPECT_THAT(error_of(path), HasSubstr("rig.yaml:13:18: stereo.mount.rpy_deg[1]: must be finite"));
}

TEST(RigFile, UnknownAndMissingKeysAreNamed) {
  const test::TempDir dir;
  std::string path = forest_rig_with(dir, "  rate_hz: 15", "  rate_hz: 15\n  fps: 15");
  EXPECT_THAT(error_of(path), HasSubstr("rig.yaml:11:3: stereo.fps: unknown key (valid here: "));
  path = forest_rig_with(dir, "  radius_m: 0.25", "  size_m: 0.25");
  EXPECT_THAT(error_of(path), HasSubstr("body.radius_m: missing"));
}

TEST(RigFile, MalformedYamlGivesItsLine) {
  const test::TempDir dir;
  const std::string path = forest_rig_with(dir, "height: 240", "height: [240");
  EXPECT_THAT(error_of(path), ::testing::ContainsRegex("rig.yaml:[0-9]+:[0-9]+: not valid YAML"));
}

}  // namespace
}  // namespace canopy::rig
