// The frontend on the simulator's rendered forest (ground-truth depth and poses) and on
// small synthetic cases.
#include "canopy/estimator/vio/stereo_frontend.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>

#include "canopy/sim/forest.hpp"
#include "canopy/sim/stereo_camera.hpp"
#include "canopy/sim/world.hpp"

namespace canopy::estimator::vio {
namespace {

StereoCamera camera_of(const sim::StereoRig& rig) {
  const auto& c = rig.camera;
  return {c.fx, c.fy, c.cx, c.cy, rig.baseline_m, c.width, c.height};
}

GrayImage view(const std::vector<std::uint8_t>& pixels, int width, int height) {
  return {width, height, width, pixels.data()};
}

const sim::World& forest() {
  static const sim::World world([] {
    sim::ForestOptions fo;
    fo.size_m = 40;
    fo.trees_per_hectare = 1000;
    fo.min_spacing_m = 1.5;
    fo.clear_radius_m = 1.0;
    return sim::generate_forest(fo);
  }());
  return world;
}

Eigen::Isometry3d body_at(double x, double yaw) {
  Eigen::Isometry3d T_WS = Eigen::Isometry3d::Identity();
  T_WS.translation() = Eigen::Vector3d(x, 0, 1.5);
  T_WS.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T_WS;
}

TEST(StereoFrontend, StereoMatchesTriangulateToTheRenderedDepth) {
  const sim::StereoRig rig;
  const StereoCamera camera = camera_of(rig);
  const StereoFrontend frontend({}, camera);
  const auto images = sim::render_stereo(forest(), rig, body_at(0, 0.3), {}, 1);
  const auto features = frontend.detect(view(images.left, camera.width, camera.height),
                                        view(images.right, camera.width, camera.height));
  ASSERT_GT(features.keypoints.size(), 300u);
  ASSERT_GT(features.stereo_matches, 150);

  std::vector<double> relative_errors;
  for (const auto& k : features.keypoints) {
    if (!k.has_stereo()) continue;
    const int u = static_cast<int>(std::lround(k.uv.x())), v = static_cast<int>(std::lround(k.uv.y()));
    const float truth = images.depth[static_cast<std::size_t>(v) * camera.width + u];
    if (!std::isfinite(truth) || truth > 15) continue;  // sky, or beyond where a 9.5 cm baseline resolves
    relative_errors.push_back(std::abs(triangulate(camera, k.uv, k.right_u).z() - truth) / truth);
  }
  ASSERT_GT(relative_errors.size(), 100u);
  std::sort(relative_errors.begin(), relative_errors.end());
  const double median = relative_errors[relative_errors.size() / 2];
  const double outliers = static_cast<double>(std::count_if(relative_errors.begin(), relative_errors.end(),
                                                            [](double e) { return e > 0.2; })) /
                          relative_errors.size();
  RecordProperty("median_relative_depth_error", std::to_string(median));
  EXPECT_LT(median, 0.05);
  EXPECT_LT(outliers, 0.1);  // keypoints on a trunk's silhouette take the background's depth
}

// Landmarks triangulated in one frame, projected into the next with the true motion, are
// found again at their projections.
TEST(StereoFrontend, MatchesProjectedLandmarksInTheNextFrame) {
  const sim::StereoRig rig;
  const StereoCamera camera = camera_of(rig);
  const StereoFrontend frontend({}, camera);
  const Eigen::Isometry3d T_WS_a = body_at(0, 0.3), T_WS_b = body_at(0.2, 0.33);
  const auto a = sim::render_stereo(forest(), rig, T_WS_a, {}, 1);
  const auto b = sim::render_stereo(forest(), rig, T_WS_b, {}, 2);
  const auto fa =
      frontend.detect(view(a.left, camera.width, camera.height), view(a.right, camera.width, camera.height));
  const auto fb =
      frontend.detect(view(b.left, camera.width, camera.height), view(b.right, camera.width, camera.height));
  const Eigen::Isometry3d T_CbCa = (T_WS_b * rig.T_SC1).inverse() * (T_WS_a * rig.T_SC1);
  std::vector<ProjectedLandmark> projected;
  for (const auto& k : fa.keypoints) {
    if (!k.has_stereo()) continue;
    const Eigen::Vector3d p_b = T_CbCa * triangulate(camera, k.uv, k.right_u);
    if (p_b.z() < 0.2) continue;
    const Eigen::Vector2d uv = camera.project(p_b);
    if (camera.in_image(uv)) projected.push_back({uv, k.descriptor});
  }
  const auto match = match_projections(projected, fb.keypoints, 15, 50, 0.9);
  int matched = 0, close = 0;
  for (std::size_t l = 0; l < projected.size(); ++l) {
    if (match[l] < 0) continue;
    ++matched;
    if ((fb.keypoints[match[l]].uv - projected[l].uv).norm() < 3) ++close;
  }
  RecordProperty("projected", std::to_string(projected.size()));
  RecordProperty("matched", std::to_string(matched));
  EXPECT_GT(matched, 100);  // of about 300 projected: enough for RANSAC and the window
  EXPECT_GT(close, 0.85 * matched);
}

// Bark is streaked along the trunk: half its FAST keypoints are edges, whose place along a
// streak is undetermined; leaf litter is blotchy: its keypoints are corners. Measured on
// this view: 0.50 of the bark's and 0.97 of the ground's keypoints are corners.
TEST(StereoFrontend, TellsTheEdgesOfBarkStreaksFromTheCornersOfLeafLitter) {
  const sim::StereoRig rig;
  const StereoCamera camera = camera_of(rig);
  const Eigen::Isometry3d T_WC = body_at(0, 0.3) * rig.T_SC1;
  const auto images = sim::render_stereo(forest(), rig, body_at(0, 0.3), {}, 1);
  // The share of corners among the keypoints on bark and on the ground.
  auto corner_shares = [&](const FrontendOptions& options) {
    const StereoFrontend frontend(options, camera);
    std::array<int, 2> keypoints{}, corners{};  // ground, trunk
    for (const auto& k : frontend.detect_keypoints(view(images.left, camera.width, camera.height))) {
      const Eigen::Vector3d ray((k.uv.x() - camera.cx) / camera.fx, (k.uv.y() - camera.cy) / camera.fy, 1);
      const auto hit = forest().cast(T_WC.translation(), T_WC.linear() * ray.normalized(), 60);
      if (!hit) continue;
      const int surface = hit->surface == sim::Surface::trunk;
      ++keypoints[surface];
      corners[surface] += k.corner;
    }
    EXPECT_GT(keypoints[0], 100);
    EXPECT_GT(keypoints[1], 100);
    return std::array<double, 2>{static_cast<double>(corners[0]) / keypoints[0],
                                 static_cast<double>(corners[1]) / keypoints[1]};
  };
  const auto [ground, bark] = corner_shares({});
  RecordProperty("bark_corner_share", std::to_string(bark));
  RecordProperty("ground_corner_share", std::to_string(ground));
  std::cout << "corners: " << bark << " of bark keypoints, " << ground << " of leaf litter's\n";
  EXPECT_LT(bark, 0.65);
  EXPECT_GT(ground, 0.9);
  FrontendOptions every_keypoint;
  every_keypoint.min_corner_ratio = 0;
  EXPECT_EQ(corner_shares(every_keypoint)[1], 1.0);
}

TEST(Triangulate, InvertsTheStereoProjection) {
  const StereoCamera camera{400, 400, 320, 240, 0.1, 640, 480};
  const Eigen::Vector3d p(0.5, -0.3, 4.0);
  const Eigen::Vector2d uv = camera.project(p);
  const double u_right = camera.project(p - Eigen::Vector3d(camera.baseline_m, 0, 0)).x();
  EXPECT_LT((triangulate(camera, uv, u_right) - p).norm(), 1e-12);
}

TEST(MatchProjections, GivesEachKeypointToOneLandmarkOnly) {
  Descriptor zero{}, one{};
  one[0] = 0x01;
  std::vector<Keypoint> keypoints(1);
  keypoints[0].uv = Eigen::Vector2d(100, 100);
  keypoints[0].descriptor = zero;
  // Both landmarks project near the keypoint; the one with the closer descriptor wins.
  const std::vector<ProjectedLandmark> landmarks = {
      {Eigen::Vector2d(101, 100), one}, {Eigen::Vector2d(99, 100), zero}, {Eigen::Vector2d(200, 200), zero}};
  const auto match = match_projections(landmarks, keypoints, 5, 50, 0.9);
  EXPECT_EQ(match, (std::vector<int>{-1, 0, -1}));
}

TEST(FrontendOptions, RejectsInconsistentDisparities) {
  FrontendOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error));
  o.stereo_max_disparity_px = 0.1;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("min < max"), std::string::npos);
}

TEST(FrontendOptions, RejectsACornerRatioOutsideZeroToOne) {
  FrontendOptions o;
  std::string error;
  o.min_corner_ratio = 1.5;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("min_corner_ratio must be in [0, 1], got 1.5"), std::string::npos) << error;
}

}  // namespace
}  // namespace canopy::estimator::vio
