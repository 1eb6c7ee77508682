#include "canopy/sim/world.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "canopy/sim/stereo_camera.hpp"

namespace canopy::sim {
namespace {

Forest forest_with(std::vector<Tree> trees) {
  Forest forest;
  forest.options.size_m = 40;
  forest.trees = std::move(trees);
  return forest;
}

// Ray casts equal the analytic ray–cylinder and ray–ground distances.
TEST(World, CastMatchesAnalyticDistances) {
  const World world(forest_with({{10, 0, 0.5, 15}}));
  const auto trunk = world.cast({0, 0, 1}, {1, 0, 0}, 100);
  ASSERT_TRUE(trunk);
  EXPECT_EQ(trunk->surface, Surface::trunk);
  EXPECT_NEAR(trunk->distance, 9.5, 1e-12);
  // Oblique ray past the trunk centre's side: distance from the circle equation.
  const Eigen::Vector3d d = Eigen::Vector3d(10, 0.3, 0).normalized();
  const auto oblique = world.cast({0, 0, 1}, d, 100);
  ASSERT_TRUE(oblique);
  const double along =
      10 * d.x() - std::sqrt(std::pow(10 * d.x(), 2) - (100 - 0.25));  // trunk centre (10, 0)
  EXPECT_NEAR(oblique->distance, along, 1e-9);
  const Eigen::Vector3d down = Eigen::Vector3d(1, 1, -1).normalized();
  const auto ground = world.cast({0, 0, 2}, down, 100);
  ASSERT_TRUE(ground);
  EXPECT_EQ(ground->surface, Surface::ground);
  EXPECT_NEAR(ground->distance, 2 * std::sqrt(3.0), 1e-12);
  EXPECT_FALSE(world.cast({0, 0, 1}, {0, 1, 0}, 100));   // sky
  EXPECT_FALSE(world.cast({0, 0, 1}, {1, 0, 0}, 5));     // beyond range
  EXPECT_FALSE(world.cast({0, 0, 20}, {1, 0, 0}, 100));  // over the trunk
}

// Every tree in a generated forest is found by rays aimed at it (the grid misses none).
TEST(World, GridFindsEveryTrunk) {
  ForestOptions options;
  options.size_m = 40;
  const World world(generate_forest(options));
  for (std::size_t i = 0; i < world.forest().trees.size(); ++i) {
    const Tree& t = world.forest().trees[i];
    const Eigen::Vector3d origin(t.x - 0.9, t.y - 0.7, 1.0);  // inside the min spacing: nothing in between
    const Eigen::Vector3d direction = (Eigen::Vector3d(t.x, t.y, 1.0) - origin).normalized();
    const auto hit = world.cast(origin, direction, 50);
    ASSERT_TRUE(hit) << i;
    EXPECT_EQ(hit->tree, static_cast<int>(i));
    EXPECT_NEAR(hit->distance, std::hypot(0.9, 0.7) - t.radius, 1e-9);
  }
}

TEST(World, SphereContactGrazingAndHeadOn) {
  const World world(forest_with({{5, 0, 0.3, 10}}));
  EXPECT_FALSE(world.sphere_contact({5 - 0.3 - 0.25 - 1e-6, 0, 2}, 0.25));
  EXPECT_TRUE(world.sphere_contact({5 - 0.3 - 0.25 + 1e-6, 0, 2}, 0.25));  // grazing
  EXPECT_TRUE(world.sphere_contact({5, 0, 2}, 0.25));                      // head-on
  EXPECT_FALSE(world.sphere_contact({5, 0, 10.3}, 0.25));                  // above the top
  EXPECT_EQ(world.sphere_contact({0, 0, 0.2}, 0.25)->surface, Surface::ground);
}

// A pixel's disparity in the rendered pair is fx·b/Z of its ground-truth depth.
TEST(StereoCamera, DisparityMatchesDepth) {
  const World world(forest_with({{6, 0.5, 0.3, 15}, {9, -1.5, 0.25, 15}}));
  StereoRig rig;
  Eigen::Isometry3d T_WS = Eigen::Isometry3d::Identity();
  T_WS.translation() = Eigen::Vector3d(0, 0, 1.5);
  const auto images = render_stereo(world, rig, T_WS, RenderOptions{}, 1);
  const auto& cam = rig.camera;
  int checked = 0;
  for (int v = 100; v < cam.height; v += 37) {
    for (int u = 40; u < cam.width; u += 41) {
      const float z = images.depth[static_cast<std::size_t>(v) * cam.width + u];
      if (!std::isfinite(z)) continue;
      // The surface point seen at (u, v), seen again from camera 2.
      const Eigen::Vector3d in_c1((u - cam.cx) / cam.fx * z, (v - cam.cy) / cam.fy * z, z);
      const Eigen::Vector3d in_c2 = (rig.T_SC2().inverse() * rig.T_SC1) * in_c1;
      const double u2 = cam.fx * in_c2.x() / in_c2.z() + cam.cx;
      EXPECT_NEAR(u - u2, cam.fx * rig.baseline_m / z, 1e-6);
      EXPECT_NEAR(in_c2.z(), z, 1e-9);  // rectified: same depth, same row
      EXPECT_NEAR(cam.fy * in_c2.y() / in_c2.z() + cam.cy, v, 1e-6);
      // And camera 2's ray through u2 meets that same point.
      const Eigen::Isometry3d T_WC2 = T_WS * rig.T_SC2();
      const Eigen::Vector3d target = T_WS * rig.T_SC1 * in_c1;
      const auto hit = world.cast(T_WC2.translation(), (target - T_WC2.translation()).normalized(), 100);
      ASSERT_TRUE(hit);
      EXPECT_NEAR((hit->point - target).norm(), 0.0, 1e-4);
      ++checked;
    }
  }
  EXPECT_GT(checked, 50);
}

// A stereo pair in the default forest from 1.5 m above its centre.
StereoImages render_in_default_forest(const RenderOptions& options, std::uint64_t frame_seed) {
  const World world(generate_forest(ForestOptions{}));
  Eigen::Isometry3d T_WS = Eigen::Isometry3d::Identity();
  T_WS.translation() = Eigen::Vector3d(0, 0, 1.5);
  return render_stereo(world, StereoRig{}, T_WS, options, frame_seed);
}

TEST(StereoCamera, SameSeedSameImages) {
  RenderOptions options;
  options.pixel_noise_stddev = 2.0;
  const auto a = render_in_default_forest(options, 5);
  const auto b = render_in_default_forest(options, 5);
  EXPECT_EQ(a.left, b.left);
  EXPECT_EQ(a.right, b.right);
  EXPECT_NE(a.left, a.right);
}

// The right view on a second thread changes when it is rendered, not what.
TEST(StereoCamera, TwoThreadsRenderTheImagesOneDoes) {
  RenderOptions one, two;
  one.pixel_noise_stddev = two.pixel_noise_stddev = 2.0;
  one.threads = 1;
  two.threads = 2;
  const auto a = render_in_default_forest(one, 7);
  const auto b = render_in_default_forest(two, 7);
  EXPECT_EQ(a.left, b.left);
  EXPECT_EQ(a.right, b.right);
  EXPECT_EQ(a.depth, b.depth);
}

TEST(RenderOptions, RejectsThreadsOtherThanOneOrTwo) {
  RenderOptions options;
  EXPECT_TRUE(options.IsValid(nullptr));
  options.threads = 3;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("threads must be 1 or 2, got 3"), std::string::npos) << error;
}

}  // namespace
}  // namespace canopy::sim
