// When detections make a loop: enough recent ones agreeing on the correction, with
// misses between them allowed up to the window.
#include "canopy/estimator/slam/detection_consistency.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace canopy::estimator::slam {
namespace {

// A keyframe flying along x at `x` m, as estimated.
Eigen::Isometry3d along_x(double x) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, 0, 1.5);
  return T;
}

// The drift a loop takes out: 3° of yaw and 0.8 m, about W's origin.
Eigen::Isometry3d drift(double yaw_deg = 3, double shift_m = 0.8) {
  Eigen::Isometry3d D = Eigen::Isometry3d::Identity();
  D.linear() = Eigen::AngleAxisd(yaw_deg * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  D.translation() = Eigen::Vector3d(shift_m, -0.5 * shift_m, 0.1);
  return D;
}

TEST(DetectionConsistency, TwoDetectionsOfTheSameDriftAreALoopEvenWithMissesBetween) {
  DetectionConsistency consistency({});
  const Eigen::Isometry3d D = drift();
  EXPECT_FALSE(consistency.detect(along_x(10), D * along_x(10)));
  for (int k = 0; k < 9; ++k) consistency.miss();
  EXPECT_TRUE(consistency.detect(along_x(15), D * along_x(15)));
  // Forgotten once they made a loop: the next detection starts anew.
  EXPECT_FALSE(consistency.detect(along_x(16), D * along_x(16)));
}

TEST(DetectionConsistency, DetectionsOutsideTheWindowDoNotCount) {
  DetectionConsistency consistency({});
  const Eigen::Isometry3d D = drift();
  EXPECT_FALSE(consistency.detect(along_x(10), D * along_x(10)));
  for (int k = 0; k < 10; ++k) consistency.miss();
  EXPECT_FALSE(consistency.detect(along_x(16), D * along_x(16)));
}

// A detection whose correction differs by 0.5 m or by 3° from the previous one's is
// another explanation of the image, not a confirmation; the one after that agrees with it.
TEST(DetectionConsistency, DetectionsThatDisagreeOnTheCorrectionAreNoLoop) {
  for (const auto& [yaw_deg, shift_m] : {std::pair{3.0, 1.3}, std::pair{6.0, 0.8}}) {
    DetectionConsistency consistency({});
    EXPECT_FALSE(consistency.detect(along_x(10), drift() * along_x(10)));
    const Eigen::Isometry3d other = drift(yaw_deg, shift_m);
    EXPECT_FALSE(consistency.detect(along_x(11), other * along_x(11)));
    EXPECT_TRUE(consistency.detect(along_x(12), other * along_x(12)));
  }
}

TEST(DetectionConsistency, ThreeDetectionsWhenAskedAndBadOptions) {
  DetectionConsistencyOptions options;
  options.consistent_detections = 3;
  DetectionConsistency consistency(options);
  const Eigen::Isometry3d D = drift();
  EXPECT_FALSE(consistency.detect(along_x(10), D * along_x(10)));
  EXPECT_FALSE(consistency.detect(along_x(11), D * along_x(11)));
  EXPECT_TRUE(consistency.detect(along_x(12), D * along_x(12)));
  options.consistent_yaw_deg = -1;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_EQ(error, "DetectionConsistencyOptions: consistent_yaw_deg must be >= 0, got -1");
  EXPECT_THROW(DetectionConsistency{options}, std::invalid_argument);
}

}  // namespace
}  // namespace canopy::estimator::slam
