// Loop verification on real images: the EuRoC V1_01 slice's first frame as the old
// keyframe (its stereo landmarks), its last frame (4.7 s later) as the current one; the
// verified relative pose against the ground truth's.
#include <gtest/gtest.h>

#include <filesystem>

#include "canopy/dataset/euroc.hpp"
#include "canopy/estimator/slam/loop_verification.hpp"
#include "canopy/rig/euroc_calibration.hpp"
#include "test_support.hpp"
#include "vio_evaluation.hpp"

namespace canopy::estimator::slam {
namespace {

namespace fs = std::filesystem;
const fs::path kSlice = test::euroc_slice();

TEST(EurocLoopVerification, RecoversTheRelativePoseOfTheSlicesEnds) {
  if (!fs::exists(kSlice / "mav0"))
    GTEST_SKIP() << "reference data not found: " << kSlice << " (../shared/data)";
  const auto sequence = dataset::read_euroc((kSlice / "mav0").string(),
                                            (kSlice / "gt_V1_01_easy_vicon2gt_openvins.csv").string());
  const rig::StereoRectifier rectifier(sequence.calibration);
  const auto& r = rectifier.rectified();
  const vio::StereoCamera camera{r.fx, r.fy, r.cx, r.cy, r.baseline_m, r.width, r.height};
  const vio::StereoFrontend frontend({}, camera);
  auto features = [&](const dataset::EurocFrame& frame) {
    std::vector<std::uint8_t> left(static_cast<std::size_t>(r.width) * r.height), right(left.size());
    rectifier.rectify(dataset::load_mono8(frame.left_path, r.width, r.height).data(),
                      dataset::load_mono8(frame.right_path, r.width, r.height).data(), left.data(),
                      right.data());
    // Corners, as the loop closer verifies with.
    auto keypoints =
        frontend.detect({r.width, r.height, r.width, left.data()}, {r.width, r.height, r.width, right.data()})
            .keypoints;
    std::erase_if(keypoints, [](const vio::Keypoint& k) { return !k.corner; });
    return keypoints;
  };
  const auto& first = sequence.frames.front();
  const auto& last = sequence.frames.back();
  std::vector<Landmark3d> landmarks;
  for (const auto& k : features(first))
    if (k.has_stereo()) landmarks.push_back({vio::triangulate(camera, k.uv, k.right_u), k.descriptor});
  auto T_WC = [&](std::int64_t stamp) {
    const auto& g = vio::test::nearest_ground_truth(sequence.ground_truth, stamp);
    Eigen::Isometry3d T_WB = Eigen::Isometry3d::Identity();
    T_WB.linear() = g.orientation.toRotationMatrix();
    T_WB.translation() = g.position;
    return T_WB * r.T_SC1;
  };
  // The ground truth as the estimates (its W is gravity-aligned), with a budget as wide as
  // the drift of a few metres of flight.
  const LoopPrior prior{T_WC(first.stamp_ns), T_WC(last.stamp_ns), 0.3, 3 * M_PI / 180};
  const LoopVerification v = verify_loop(landmarks, features(last), camera, prior, {});
  ASSERT_TRUE(v.accepted()) << name_of(v.verdict) << ": " << v.matches << " matches, " << v.inliers
                            << " inliers";

  const Eigen::Isometry3d truth = T_WC(first.stamp_ns).inverse() * T_WC(last.stamp_ns);
  const double position_error_m = (v.T_ColdCnew.translation() - truth.translation()).norm();
  const double angle_error_deg =
      Eigen::AngleAxisd(v.T_ColdCnew.linear().transpose() * truth.linear()).angle() * 180 / M_PI;
  std::cout << landmarks.size() << " landmarks, " << v.matches << " matches, " << v.inliers
            << " inliers; error " << 1000 * position_error_m << " mm, " << angle_error_deg
            << " deg (truth moved " << 1000 * truth.translation().norm() << " mm)\n";
  EXPECT_LT(position_error_m, 0.01);
  // Measured 0.045° against vicon2gt (0.33° before verification used corners only; issue
  // 18 asks 0.3°). Over this nearly still pair the references disagree by more: vicon2gt
  // turns 0.15° mostly about the body's z, the gyroscope integrated with vicon2gt's own
  // biases 0.46° about it; 0.5° is what the data can confirm.
  EXPECT_LT(angle_error_deg, 0.5);
}

}  // namespace
}  // namespace canopy::estimator::slam
