// The estimator on the real EuRoC V1_01 slice (95 frames, nearly at rest): static
// initialisation against the ground truth's attitude and gyroscope bias, and the
// position drift over the slice.
#include <gtest/gtest.h>

#include <filesystem>

#include "canopy/dataset/euroc.hpp"
#include "canopy/estimator/vio/visual_inertial_odometry.hpp"
#include "test_support.hpp"
#include "vio_evaluation.hpp"

namespace canopy::estimator::vio {
namespace {

namespace fs = std::filesystem;
const fs::path kSlice = ::canopy::test::euroc_slice();

TEST(EurocVio, InitialisesTracksAndHoldsStillOnTheSlice) {
  if (!fs::exists(kSlice / "mav0"))
    GTEST_SKIP() << "reference data not found: " << kSlice << " (../shared/data)";
  const test::EurocRun run =
      test::run_euroc((kSlice / "mav0").string(), (kSlice / "gt_V1_01_easy_vicon2gt_openvins.csv").string());
  ASSERT_GT(run.updates.size(), 90u) << "frames before initialisation: "
                                     << run.counters.frames_before_initialisation;
  EXPECT_FALSE(run.counters.moving_initialisation);

  // Gravity in S: the estimate's and the ground truth's, at the first frame.
  const auto& first = run.updates.front().latest;
  const auto& gt_first = test::nearest_ground_truth(run.sequence.ground_truth, run.stamps.front());
  const Eigen::Vector3d up_est = first.T_WS.linear().transpose() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d up_gt =
      gt_first.orientation.toRotationMatrix().transpose() * Eigen::Vector3d::UnitZ();
  const double gravity_error_deg = std::acos(std::clamp(up_est.dot(up_gt), -1.0, 1.0)) * 180 / M_PI;
  RecordProperty("gravity_error_deg", std::to_string(gravity_error_deg));
  EXPECT_LT(gravity_error_deg, 1.0);

  // Gyroscope bias: static initialisation and after the slice, against vicon2gt's.
  const auto& last = run.updates.back().latest;
  const auto& gt_last = test::nearest_ground_truth(run.sequence.ground_truth, run.stamps.back());
  RecordProperty("gyro_bias_error_first", std::to_string((first.gyro_bias - gt_first.gyro_bias).norm()));
  RecordProperty("gyro_bias_error_last", std::to_string((last.gyro_bias - gt_last.gyro_bias).norm()));
  EXPECT_LT((first.gyro_bias - gt_first.gyro_bias).cwiseAbs().maxCoeff(), 0.003);
  EXPECT_LT((last.gyro_bias - gt_last.gyro_bias).cwiseAbs().maxCoeff(), 0.003);

  // Position drift: the estimated displacement over the slice against the ground truth's
  // (2.2 mm), the ground truth's world rotated onto the estimate's at the first frame.
  const Eigen::Matrix3d R_est_gt = first.T_WS.linear() * gt_first.orientation.toRotationMatrix().transpose();
  const Eigen::Vector3d moved_est = last.T_WS.translation() - first.T_WS.translation();
  const Eigen::Vector3d moved_gt = R_est_gt * (gt_last.position - gt_first.position);
  const double drift_m = (moved_est - moved_gt).norm();
  RecordProperty("drift_m", std::to_string(drift_m));
  EXPECT_LT(drift_m, 0.05);
  int lost = 0;
  for (const auto& u : run.updates) lost += u.status == TrackingStatus::kLost;
  EXPECT_EQ(lost, 0);
}

}  // namespace
}  // namespace canopy::estimator::vio
