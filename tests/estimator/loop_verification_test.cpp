// Geometric verification of loop candidates: the relative pose from the candidate's
// landmarks, and the refusals that keep false loops out.
#include "canopy/estimator/slam/loop_verification.hpp"

#include <gtest/gtest.h>

#include <random>

#include "canopy/sim/forest.hpp"
#include "canopy/sim/stereo_camera.hpp"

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

// The estimates of the two cameras: the old one level, looking along W's x; the current
// one where the truth puts it, moved by a drift of `drift_m` sideways and `drift_deg` of
// yaw (roll and pitch exact, as gravity keeps them).
LoopPrior prior_for(const Scene& s, double drift_m = 0.3, double drift_deg = 1.5) {
  LoopPrior prior;
  prior.T_WCold.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  prior.T_WCold.translation() = Eigen::Vector3d(4, 2, 1.5);
  Eigen::Isometry3d drift = Eigen::Isometry3d::Identity();
  drift.linear() = Eigen::AngleAxisd(drift_deg * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  drift.translation() = Eigen::Vector3d(0, drift_m, 0);
  prior.T_WCnew = drift * prior.T_WCold * s.T_ColdCnew;
  prior.max_position_error_m = 1.0;
  prior.max_yaw_error_rad = 5 * M_PI / 180;
  return prior;
}

TEST(LoopVerification, RecoversTheRelativePoseOfARevisitedPlace) {
  const Scene s = make_scene();
  const LoopVerification v = verify_loop(s.landmarks, s.keypoints, kCamera, prior_for(s), {});
  ASSERT_TRUE(v.accepted()) << name_of(v.verdict);
  EXPECT_GE(v.matches, 140);
  EXPECT_GE(v.inliers, 140);
  EXPECT_EQ(v.stereo_inliers, v.inliers);
  EXPECT_LT((v.T_ColdCnew.translation() - s.T_ColdCnew.translation()).norm(), 0.01);
  EXPECT_LT(angle_deg(v.T_ColdCnew.linear().transpose() * s.T_ColdCnew.linear()), 0.1);
  const LoopVerification again = verify_loop(s.landmarks, s.keypoints, kCamera, prior_for(s), {});
  EXPECT_TRUE(again.T_ColdCnew.isApprox(v.T_ColdCnew, 0.0));
}

// A revisit changes descriptors: for two landmarks in three the current keypoint is 40
// bits off, and three keypoints elsewhere in the image are nearer (20 bits). Over the
// whole image those landmarks' nearest are the wrong ones; the pose the other third agree
// on finds the right ones where it projects the landmarks.
TEST(LoopVerification, SearchByProjectionFindsTheLandmarksWhoseNearestDescriptorsAreElsewhere) {
  Scene s = make_scene();
  std::mt19937_64 rng(7);
  const auto flip_bits = [&](const vio::Descriptor& original, int bits) {
    vio::Descriptor d = original;
    while (vio::hamming_distance(d, original) < bits) {
      const std::size_t bit = rng() % (8 * d.size());
      const auto mask = static_cast<std::uint8_t>(1u << (bit % 8));
      if ((d[bit / 8] ^ original[bit / 8]) & mask) continue;  // each bit flipped once
      d[bit / 8] ^= mask;
    }
    return d;
  };
  const std::size_t landmarks = s.landmarks.size();
  for (std::size_t l = 0; l < landmarks; ++l) {
    if (l % 3 == 0) continue;
    const vio::Descriptor& d = s.landmarks[l].descriptor;
    s.keypoints[l].descriptor = flip_bits(d, 40);
    for (int decoy = 0; decoy < 3; ++decoy) {
      vio::Keypoint k;
      k.uv = Eigen::Vector2d(double(rng() % 320), double(rng() % 240));
      k.descriptor = flip_bits(d, 20);
      s.keypoints.push_back(k);
    }
  }
  const LoopVerification v = verify_loop(s.landmarks, s.keypoints, kCamera, prior_for(s), {});
  ASSERT_TRUE(v.accepted()) << name_of(v.verdict);
  EXPECT_GE(v.inliers, 140);
  EXPECT_LT((v.T_ColdCnew.translation() - s.T_ColdCnew.translation()).norm(), 0.01);
}

// The image agrees with the pose but the frame's own stereo says everything is 1.5 times
// farther: not the place the candidate's landmarks describe.
TEST(LoopVerification, RefusesAPoseTheStereoDepthContradicts) {
  const Scene s = make_scene(1.5);
  const LoopVerification v = verify_loop(s.landmarks, s.keypoints, kCamera, prior_for(s), {});
  EXPECT_FALSE(v.accepted());
  EXPECT_TRUE(v.verdict == LoopVerdict::too_few_inliers || v.verdict == LoopVerdict::stereo_inconsistent)
      << name_of(v.verdict);
}

// The place is right, but the estimates put it farther than their drift budget allows:
// no pose is looked for there (the closer would refuse it anyway).
TEST(LoopVerification, LooksForThePoseOnlyWithinTheDriftBudget) {
  const Scene s = make_scene();
  LoopPrior far = prior_for(s, 2.0, 1.5);
  EXPECT_EQ(verify_loop(s.landmarks, s.keypoints, kCamera, far, {}).verdict, LoopVerdict::too_few_inliers);
  far.max_position_error_m = 3.0;
  EXPECT_TRUE(verify_loop(s.landmarks, s.keypoints, kCamera, far, {}).accepted());
  LoopPrior turned = prior_for(s, 0.3, 8);
  EXPECT_EQ(verify_loop(s.landmarks, s.keypoints, kCamera, turned, {}).verdict, LoopVerdict::too_few_inliers);
}

// Repeated texture: the descriptors match but the keypoints sit anywhere, as when bark
// looks alike on another trunk.
TEST(LoopVerification, RefusesMatchesNoPoseExplains) {
  Scene s = make_scene();
  std::mt19937_64 rng(9);
  for (auto& k : s.keypoints) k.uv = Eigen::Vector2d(double(rng() % 320), double(rng() % 240));
  const LoopVerification v = verify_loop(s.landmarks, s.keypoints, kCamera, prior_for(s), {});
  EXPECT_EQ(v.verdict, LoopVerdict::too_few_inliers);
}

TEST(LoopVerification, RefusesAnotherPlaceAndBadOptions) {
  Scene s = make_scene();
  std::mt19937_64 rng(11);
  for (auto& l : s.landmarks) l.descriptor = random_descriptor(rng);
  const LoopVerification v = verify_loop(s.landmarks, s.keypoints, kCamera, prior_for(s), {});
  EXPECT_EQ(v.verdict, LoopVerdict::too_few_matches);
  LoopVerificationOptions o;
  o.min_stereo_consistent = 1.5;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "LoopVerificationOptions: min_stereo_consistent must be in [0, 1], got 1.5");
  EXPECT_THROW(verify_loop(s.landmarks, s.keypoints, kCamera, prior_for(s), o), std::invalid_argument);
}

// Revisits as a lawnmower's second pass flies them, rendered by the simulator: 1 m to the
// side of the first pass and turned 10°, with the estimate 0.5 m and 2° off. At least
// four of five verify (the fifth has 15 agreeing landmarks of 20 needed), each with its
// pose within 0.25 m and 2° of the truth; a view 10 m farther on (a place the first pass
// never saw from there) verifies never.
TEST(LoopVerification, VerifiesSimulatedRevisitsFromTheSide) {
  sim::ForestOptions forest_options;
  forest_options.size_m = 100;
  sim::Forest forest = sim::generate_forest(forest_options);
  std::erase_if(forest.trees, [](const sim::Tree& t) { return std::abs(t.y) < 2.5 + t.radius; });  // the lane
  const sim::World world(std::move(forest));
  sim::StereoRig rig;
  rig.camera = {320, 240, kCamera.fx, kCamera.fy, kCamera.cx, kCamera.cy};
  const vio::StereoCamera camera{kCamera.fx, kCamera.fy, kCamera.cx, kCamera.cy, rig.baseline_m, 320, 240};
  const vio::StereoFrontend frontend({}, camera);
  sim::RenderOptions render;
  render.pixel_noise_stddev = 2.0;
  std::uint64_t frame = 0;
  struct View {
    Eigen::Isometry3d T_WC;
    std::vector<vio::Keypoint> keypoints;
  };
  const auto view = [&](double x, double y, double yaw_deg) {
    Eigen::Isometry3d T_WS = Eigen::Isometry3d::Identity();
    T_WS.linear() = Eigen::AngleAxisd(yaw_deg * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T_WS.translation() = Eigen::Vector3d(x, y, 1.5);
    const sim::StereoImages images = sim::render_stereo(world, rig, T_WS, render, ++frame);
    return View{
        T_WS * rig.T_SC1,
        frontend.detect({320, 240, 320, images.left.data()}, {320, 240, 320, images.right.data()}).keypoints};
  };
  Eigen::Isometry3d drift = Eigen::Isometry3d::Identity();
  drift.linear() = Eigen::AngleAxisd(2 * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  drift.translation() = Eigen::Vector3d(0.3, -0.4, 0.05);
  int verified = 0;
  for (const double x : {-15.0, -10.0, -5.0, 0.0, 5.0}) {
    const View first = view(x, 0, 0);
    std::vector<Landmark3d> landmarks;
    for (const vio::Keypoint& k : first.keypoints)
      if (k.has_stereo()) landmarks.push_back({vio::triangulate(camera, k.uv, k.right_u), k.descriptor});
    for (const double ahead : {0.3, 10.0}) {
      const View second = view(x + ahead, 1.0, 10);
      const LoopPrior prior{first.T_WC, drift * second.T_WC, 2.0, 5 * M_PI / 180};
      const LoopVerification v = verify_loop(landmarks, second.keypoints, camera, prior, {});
      if (ahead > 1) {
        EXPECT_FALSE(v.accepted()) << "x " << x << ": " << v.inliers << " inliers";
        continue;
      }
      if (!v.accepted()) continue;
      ++verified;
      const Eigen::Isometry3d error = (first.T_WC.inverse() * second.T_WC).inverse() * v.T_ColdCnew;
      EXPECT_LT(error.translation().norm(), 0.25) << "x " << x;
      EXPECT_LT(angle_deg(error.linear()), 2.0) << "x " << x;
    }
  }
  EXPECT_GE(verified, 4);
}

}  // namespace
}  // namespace canopy::estimator::slam
