#include "canopy/msgs/transforms.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace canopy::msgs {
namespace {

Eigen::Isometry3d mount() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.1, 0.05, -0.02);
  return T;
}

TEST(StaticTransforms, FindsATransformAndItsInverse) {
  const auto message = tf_message({{"S", "C1", mount()}}, Time{5});
  ASSERT_EQ(message.transforms().size(), 1u);
  EXPECT_EQ(message.transforms()[0].header().frame_id(), "S");
  EXPECT_EQ(message.transforms()[0].child_frame_id(), "C1");
  StaticTransforms known("/tf_static", std::chrono::seconds(5));
  known.add(message);
  EXPECT_TRUE(known.find("S", "C1", Time{0})->isApprox(mount(), 1e-12));
  EXPECT_TRUE(known.find("C1", "S", Time{0})->isApprox(mount().inverse(), 1e-12));
  EXPECT_FALSE(known.find("S", "C2", Time{0}));
}

TEST(OpticalAxisText, RoundsToThreeDecimalsWithoutNegativeZero) {
  EXPECT_EQ(optical_axis_text(mount()), "(0.389, 0, 0.921)");
  Eigen::Isometry3d level = Eigen::Isometry3d::Identity();
  level.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  EXPECT_EQ(optical_axis_text(level), "(1, 0, 0)");
  level.linear() = level.linear() * Eigen::AngleAxisd(-1e-9, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_EQ(optical_axis_text(level), "(1, 0, 0)");  // -1e-9 rounds to 0, printed without a sign
}

TEST(StaticTransforms, AccumulatesMessagesAndANewerMountReplacesTheOlder) {
  StaticTransforms known("/tf_static", std::chrono::seconds(5));
  known.add(tf_message({{"S", "C1", Eigen::Isometry3d::Identity()}}, Time{0}));
  known.add(tf_message({{"S", "C2", mount()}}, Time{0}));
  known.add(tf_message({{"S", "C1", mount()}}, Time{0}));
  EXPECT_TRUE(known.find("S", "C1", Time{0})->isApprox(mount(), 1e-12));
  EXPECT_TRUE(known.find("S", "C2", Time{0})->isApprox(mount(), 1e-12));
}

TEST(StaticTransforms, WaitsThenNamesTheMissingTransformAndTopic) {
  std::vector<std::string> notes;
  StaticTransforms known("/tf_static", std::chrono::seconds(5), [&](const std::string& note, bool problem) {
    notes.push_back((problem ? "problem: " : "") + note);
  });
  EXPECT_FALSE(known.find("S", "C1", Time{1'000'000'000}));
  EXPECT_EQ(notes, std::vector<std::string>{"waiting for the mount of C1 in S on /tf_static"});
  EXPECT_FALSE(known.find("S", "C1", Time{6'000'000'000}));  // 5 s after the first miss: still waiting
  EXPECT_EQ(notes.size(), 1u);                               // said once
  try {
    known.find("S", "C1", Time{6'000'000'001});
    FAIL() << "no error after the timeout";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(),
                ::testing::HasSubstr("no transform S → C1 on topic '/tf_static' after waiting 5000 ms"));
  }
}

TEST(StaticTransforms, IgnoresNonFiniteTransforms) {
  Eigen::Isometry3d bad = mount();
  bad.translation().x() = std::nan("");
  std::vector<std::string> notes;
  StaticTransforms known("/tf_static", std::chrono::seconds(1), [&](const std::string& note, bool problem) {
    notes.push_back((problem ? "problem: " : "") + note);
  });
  known.add(tf_message({{"S", "C1", bad}}, Time{0}));
  ASSERT_FALSE(notes.empty());
  EXPECT_EQ(notes[0], "problem: ignored the mount of C1 in S on /tf_static: it is not finite");
  EXPECT_FALSE(known.find("S", "C1", Time{0}));
}

}  // namespace
}  // namespace canopy::msgs
