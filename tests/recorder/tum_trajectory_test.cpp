#include "canopy/recorder/tum_trajectory.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace canopy::recorder {
namespace {

TEST(TumTrajectory, OneLinePerPoseWithAUnitQuaternion) {
  PoseSample s{12.5, {1, -2, 0.25}, Eigen::Quaterniond(2, 0, 0, 0)};  // not normalised
  EXPECT_EQ(tum_line(s),
            "12.500000000 1.000000 -2.000000 0.250000 0.000000000 0.000000000 0.000000000 1.000000000\n");
}

TEST(TumTrajectory, WritesAHeaderAndTheSamplesAndNamesAnUnwritableFile) {
  test::TempDir dir;
  const std::string path = (dir.path() / "t.tum").string();
  write_tum(path, {{0, {0, 0, 0}, {}}, {0.1, {1, 0, 0}, {}}});
  const std::string text = dir.read("t.tum");
  EXPECT_EQ(text.rfind("# timestamp tx ty tz qx qy qz qw\n0.000000000 0.000000 ", 0), 0u) << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 3);
  try {
    write_tum((dir.path() / "no/such/t.tum").string(), {});
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no/such/t.tum"), std::string::npos);
  }
}

}  // namespace
}  // namespace canopy::recorder
