// The estimator on the real EuRoC V1_01 slice (95 frames, nearly at rest): static
// initialisation against the ground truth's attitude and gyroscope bias, and the
// position drift over the slice.
#include <gtest/gtest.h>

#include <filesystem>

#include "canopy/dataset/euroc.hpp"
#include "canopy/estimator/vio/visual_inertial_odometry.hpp"

namespace canopy::estimator::vio {
namespace {

namespace fs = std::filesystem;
const fs::path kSlice = fs::path(CANOPY_SOURCE_DIR) / "../shared/data/euroc_v1_01_micro";

struct SliceRun {
  std::vector<VioUpdate> updates;
  std::vector<std::int64_t> stamps;
  dataset::EurocSequence sequence;
  VioCounters counters;
};

SliceRun run_slice() {
  SliceRun run;
  run.sequence = dataset::read_euroc((kSlice / "mav0").string(),
                                     (kSlice / "gt_V1_01_easy_vicon2gt_openvins.csv").string());
  const dataset::StereoRectifier rectifier(run.sequence.calibration);
  const auto& r = rectifier.rectified();
  const auto& imu = run.sequence.calibration.imu;
  VioOptions o;
  o.camera = {r.fx, r.fy, r.cx, r.cy, r.baseline_m, r.width, r.height};
  o.T_SC = r.T_SC1;
  o.imu = {imu.gyro_noise_density, imu.gyro_random_walk, imu.accel_noise_density, imu.accel_random_walk};
  VisualInertialOdometry vio(o);
  std::size_t next = 0;
  const int w = r.width, h = r.height;
  std::vector<std::uint8_t> left(static_cast<std::size_t>(w) * h), right(left.size());
  for (const auto& frame : run.sequence.frames) {
    while (next < run.sequence.imu.size() && run.sequence.imu[next].stamp_ns <= frame.stamp_ns) {
      const auto& s = run.sequence.imu[next++];
      vio.add_imu({s.stamp_ns, s.angular_velocity, s.linear_acceleration});
    }
    const auto raw_left = dataset::load_mono8(frame.left_path, w, h);
    const auto raw_right = dataset::load_mono8(frame.right_path, w, h);
    rectifier.rectify(raw_left.data(), raw_right.data(), left.data(), right.data());
    if (auto u = vio.add_frame(frame.stamp_ns, {w, h, w, left.data()}, {w, h, w, right.data()})) {
      run.updates.push_back(*u);
      run.stamps.push_back(frame.stamp_ns);
    }
  }
  run.counters = vio.counters();
  return run;
}

const dataset::EurocGroundTruth& nearest(const std::vector<dataset::EurocGroundTruth>& gt, std::int64_t t) {
  return *std::min_element(gt.begin(), gt.end(), [&](const auto& a, const auto& b) {
    return std::abs(a.stamp_ns - t) < std::abs(b.stamp_ns - t);
  });
}

TEST(EurocVio, InitialisesTracksAndHoldsStillOnTheSlice) {
  if (!fs::exists(kSlice / "mav0"))
    GTEST_SKIP() << "reference data not found: " << kSlice << " (../shared/data)";
  const SliceRun run = run_slice();
  ASSERT_GT(run.updates.size(), 90u) << "frames before initialisation: "
                                     << run.counters.frames_before_initialisation;
  EXPECT_FALSE(run.counters.moving_initialisation);

  // Gravity in S: the estimate's and the ground truth's, at the first frame.
  const auto& first = run.updates.front().latest;
  const auto& gt_first = nearest(run.sequence.ground_truth, run.stamps.front());
  const Eigen::Vector3d up_est = first.T_WS.linear().transpose() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d up_gt =
      gt_first.orientation.toRotationMatrix().transpose() * Eigen::Vector3d::UnitZ();
  const double gravity_error_deg = std::acos(std::clamp(up_est.dot(up_gt), -1.0, 1.0)) * 180 / M_PI;
  RecordProperty("gravity_error_deg", std::to_string(gravity_error_deg));
  EXPECT_LT(gravity_error_deg, 1.0);

  // Gyroscope bias: static initialisation and after the slice, against vicon2gt's.
  const auto& last = run.updates.back().latest;
  const auto& gt_last = nearest(run.sequence.ground_truth, run.stamps.back());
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
