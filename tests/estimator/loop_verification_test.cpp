// Geometric verification of loop candidates: the relative pose from the candidate's
// landmarks, and the refusals that keep false loops out.
#include "canopy/estimator/slam/loop_verification.hpp"

#include <gtest/gtest.h>

#include <random>

namespace canopy::estimator::slam {
namespace {

const vio::StereoCamera kCamera{190, 190, 159.5, 119.5, 0.1, 320, 240};

struct Scene {
  std::vector<Landmark3d> landmarks;     // in the old keyframe's camera
  std::vector<vio::Keypoint> keypoints;  // in the current frame
  Eigen::Isometry3d T_ColdCnew = Eigen::Isometry3d::Identity();
};

vio::Descriptor random_descriptor(std::mt19937_64& rng) {
  vio::Descriptor d;
  for (auto& byte : d) byte = static_cast<std::uint8_t>(rng());
  return d;
}

// 150 landmarks 2–8 m in front of the old camera, seen from 0.8 m to the side and turned
// 8°, with 0.3 px noise, 6 flipped descriptor bits and stereo depth scaled by
// `depth_scale` (1: the truth); 60 more keypoints that match nothing.
Scene make_scene(double depth_scale = 1.0) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> pixel(0, 0.3);
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * double(rng() >> 11) * 0x1.0p-53; };
  Scene s;
  s.T_ColdCnew.translation() = Eigen::Vector3d(0.8, -0.1, 0.3);
  s.T_ColdCnew.linear() =
      Eigen::AngleAxisd(8 * M_PI / 180, Eigen::Vector3d(0.1, 1, 0).normalized()).toRotationMatrix();
  const Eigen::Isometry3d T_CnewCold = s.T_ColdCnew.inverse();
  while (s.landmarks.size() < 150) {
    const double z = uniform(2, 8);
    const Eigen::Vector3d p_old(uniform(-0.6, 0.6) * z, uniform(-0.45, 0.45) * z, z);
    const Eigen::Vector3d p_new = T_CnewCold * p_old;
    if (p_new.z() < 1 || !kCamera.in_image(kCamera.project(p_new), 5)) continue;
    Landmark3d l{p_old, random_descriptor(rng)};
    vio::Keypoint k;
    k.uv = kCamera.project(p_new) + Eigen::Vector2d(pixel(rng), pixel(rng));
    k.descriptor = l.descriptor;
    for (int bit = 0; bit < 6; ++bit) k.descriptor[rng() % 32] ^= std::uint8_t(1u << (rng() % 8));
    k.right_u = k.uv.x() - kCamera.fx * kCamera.baseline_m / (depth_scale * p_new.z());
    s.landmarks.push_back(l);
    s.keypoints.push_back(k);
  }
  for (int i = 0; i < 60; ++i) {
    vio::Keypoint k;
    k.uv = Eigen::Vector2d(uniform(0, 320), uniform(0, 240));
    k.descriptor = random_descriptor(rng);
    s.keypoints.push_back(k);
  }
  return s;
}

double angle_deg(const Eigen::Matrix3d& R) { return Eigen::AngleAxisd(R).angle() * 180 / M_PI; }

TEST(LoopVerification, RecoversTheRelativePoseOfARevisitedPlace) {
  const Scene s = make_scene();
  const LoopVerification v = verify_loop(s.landmarks, s.keypoints, kCamera, {});
  ASSERT_TRUE(v.accepted()) << name_of(v.verdict);
  EXPECT_GE(v.matches, 140);
  EXPECT_GE(v.inliers, 140);
  EXPECT_EQ(v.stereo_inliers, v.inliers);
  EXPECT_LT((v.T_ColdCnew.translation() - s.T_ColdCnew.translation()).norm(), 0.01);
  EXPECT_LT(angle_deg(v.T_ColdCnew.linear().transpose() * s.T_ColdCnew.linear()), 0.1);
  const LoopVerification again = verify_loop(s.landmarks, s.keypoints, kCamera, {});
  EXPECT_TRUE(again.T_ColdCnew.isApprox(v.T_ColdCnew, 0.0));
}

// The image agrees with the pose but the frame's own stereo says everything is 1.5 times
// farther: not the place the candidate's landmarks describe.
TEST(LoopVerification, RefusesAPoseTheStereoDepthContradicts) {
  const Scene s = make_scene(1.5);
  const LoopVerification v = verify_loop(s.landmarks, s.keypoints, kCamera, {});
  EXPECT_EQ(v.verdict, LoopVerdict::stereo_inconsistent);
  EXPECT_LT(v.stereo_consistent, 0.2 * v.stereo_inliers);
}

// Repeated texture: the descriptors match but the keypoints sit anywhere, as when bark
// looks alike on another trunk.
TEST(LoopVerification, RefusesMatchesNoPoseExplains) {
  Scene s = make_scene();
  std::mt19937_64 rng(9);
  for (auto& k : s.keypoints) k.uv = Eigen::Vector2d(double(rng() % 320), double(rng() % 240));
  const LoopVerification v = verify_loop(s.landmarks, s.keypoints, kCamera, {});
  EXPECT_FALSE(v.accepted());
  EXPECT_TRUE(v.verdict == LoopVerdict::too_few_inliers || v.verdict == LoopVerdict::low_inlier_ratio)
      << name_of(v.verdict);
}

TEST(LoopVerification, RefusesAnotherPlaceAndBadOptions) {
  Scene s = make_scene();
  std::mt19937_64 rng(11);
  for (auto& l : s.landmarks) l.descriptor = random_descriptor(rng);
  const LoopVerification v = verify_loop(s.landmarks, s.keypoints, kCamera, {});
  EXPECT_EQ(v.verdict, LoopVerdict::too_few_matches);
  LoopVerificationOptions o;
  o.min_inlier_ratio = 1.5;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "LoopVerificationOptions: min_inlier_ratio must be in [0, 1], got 1.5");
  EXPECT_THROW(verify_loop(s.landmarks, s.keypoints, kCamera, o), std::invalid_argument);
}

}  // namespace
}  // namespace canopy::estimator::slam
