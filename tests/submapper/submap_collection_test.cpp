#include "canopy/submapper/submap_collection.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "canopy/rig/rig_file.hpp"
#include "canopy/sim/stereo_camera.hpp"
#include "canopy/sim/world.hpp"
#include "test_poses.hpp"

namespace canopy::submapper {
namespace {

using test::pose;

TEST(SubmapperOptions, DefaultsAreValid) {
  std::string error;
  EXPECT_TRUE(SubmapperOptions{}.IsValid(&error)) << error;
}

// T_KC = T_WK⁻¹ · T_WS · T_SC with non-trivial poses: a point through both paths.
TEST(CameraInSubmap, Composition) {
  const Eigen::Isometry3d T_WK = pose(1, 2, 0.5, 0.7) * Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX());
  const Eigen::Isometry3d T_WS = pose(-3, 4, 1.5, -1.1) * Eigen::AngleAxisd(-0.1, Eigen::Vector3d::UnitY());
  const Eigen::Isometry3d T_SC = rig::camera_mount({0.10, 0.0475, 0.0}, {0, 0, 0});
  const Eigen::Vector3d p_C(0.3, -0.2, 4.0);
  const Eigen::Vector3d p_W = T_WS * (T_SC * p_C);
  EXPECT_LT((camera_in_submap(T_WK, T_WS, T_SC) * p_C - T_WK.inverse() * p_W).norm(), 1e-12);
}

// A forest of known trunks, depth rendered from three poses and integrated: occupied
// voxels lie within one voxel of a trunk or the ground, and the space the camera saw
// through is observed free.
TEST(SubmapCollection, IntegratesKnownCylinders) {
  sim::Forest forest;
  forest.options.size_m = 30;
  forest.trees = {{4, 0.5, 0.3, 10}, {5, -1.5, 0.2, 10}, {3.5, 2.0, 0.25, 10}};
  const sim::World world(forest);
  sim::StereoRig rig;
  rig.camera = {160, 120, 95, 95, 79.5, 59.5};
  SubmapperOptions options;
  SubmapCollection map(options);
  map.add_keyframe(0, pose(0, 0, 1.5, 0));
  std::vector<float> depth(160 * 120);
  std::vector<std::uint8_t> image(160 * 120);
  for (const double y : {-0.5, 0.0, 0.5}) {
    const Eigen::Isometry3d T_WS = pose(0, y, 1.5, 0.05 * y);
    sim::render_view(world, rig.camera, T_WS * rig.T_SC1, {}, image.data(), depth.data(), 1);
    const auto report = map.integrate({160, 120, 95, 95, 79.5, 59.5, depth.data()}, T_WS, rig.T_SC1);
    EXPECT_GT(report.points, 1000u);
  }
  const auto occupied = map.occupied_voxels_W(0);
  ASSERT_GT(occupied.size(), 200u);
  for (const Eigen::Vector3d& c : occupied) {
    double nearest = std::abs(c.z());  // the ground
    for (const auto& t : forest.trees)
      nearest = std::min(nearest, std::abs(std::hypot(c.x() - t.x, c.y() - t.y) - t.radius));
    EXPECT_LE(nearest, options.resolution_m) << c.transpose();
  }
  // Between the camera and the first trunk the space is free.
  for (const double x : {1.0, 2.0, 3.0}) EXPECT_TRUE(map.observed_free(0, Eigen::Vector3d(x, 0.5, 1.5))) << x;
  EXPECT_TRUE(map.occupied(0, Eigen::Vector3d(3.72, 0.5, 1.5)));  // the trunk's near side at x = 4 − 0.3
  EXPECT_FALSE(map.log_odds(0, Eigen::Vector3d(-5, 0, 1.5)).has_value());  // behind the camera: never seen
  EXPECT_GT(map.memory_bytes(), 0u);
  EXPECT_FALSE(map.binary(0).empty());
}

// The iso-surface of a trunk seen from all around lies close to its true surface.
// Re-estimating an anchor keyframe moves its submap rigidly, and only its submap.
TEST(SubmapCollection, PoseUpdatesMoveOnlyTheirSubmap) {
  SubmapperOptions options;
  options.keyframes_per_submap = 1;
  SubmapCollection map(options);
  std::vector<float> depth(40 * 30, 2.95f);  // a wall 2.95 m ahead, mid-voxel
  for (std::uint64_t k = 0; k < 3; ++k) {
    const Eigen::Isometry3d T_WS = pose(10.0 * k, 0, 1.5, 0);
    map.add_keyframe(k, T_WS);
    map.integrate({40, 30, 30, 30, 19.5, 14.5, depth.data()}, T_WS,
                  rig::camera_mount({0.10, 0.0475, 0.0}, {0, 0, 0}));
  }
  ASSERT_EQ(map.size(), 3u);
  EXPECT_TRUE(map.frozen(0));
  EXPECT_FALSE(map.frozen(2));
  const Eigen::Vector3d wall_point(10 + 0.1 + 2.95, 0.05, 1.5);
  ASSERT_TRUE(map.occupied(1, wall_point));
  const auto before = map.log_odds(1, wall_point);
  const Eigen::Isometry3d correction = pose(0.4, -0.3, 0.1, 0.2);
  const auto moved = map.update_poses({{1, correction * map.T_WK(1)}, {42, pose(0, 0, 0, 0)}});
  ASSERT_EQ(moved, std::vector<std::size_t>{1});
  EXPECT_TRUE(map.occupied(1, correction * wall_point));
  EXPECT_EQ(map.log_odds(1, correction * wall_point), before);  // the same voxel, moved
  EXPECT_TRUE(map.T_WK(0).isApprox(pose(0, 0, 1.5, 0)));
  EXPECT_TRUE(map.T_WK(2).isApprox(pose(20, 0, 1.5, 0)));
}

// Memory is kept per submap version: it follows every integration, and the total is the
// sum of the submaps'.
TEST(SubmapCollection, MemoryFollowsIntegrations) {
  SubmapperOptions options;
  options.keyframes_per_submap = 1;
  SubmapCollection map(options);
  const Eigen::Isometry3d T_SC = rig::camera_mount({0.10, 0.0475, 0.0}, {0, 0, 0});
  std::vector<float> depth(40 * 30, 2.95f);
  map.add_keyframe(0, pose(0, 0, 1.5, 0));
  const std::size_t empty = map.memory_bytes(0);
  map.integrate({40, 30, 30, 30, 19.5, 14.5, depth.data()}, pose(0, 0, 1.5, 0), T_SC);
  const std::size_t one_frame = map.memory_bytes(0);
  EXPECT_GT(one_frame, empty);
  std::fill(depth.begin(), depth.end(), 5.95f);  // a farther wall: more voxels
  map.integrate({40, 30, 30, 30, 19.5, 14.5, depth.data()}, pose(0, 0.3, 1.5, 0.1), T_SC);
  EXPECT_GT(map.memory_bytes(0), one_frame);
  map.add_keyframe(1, pose(1, 0, 1.5, 0));
  map.integrate({40, 30, 30, 30, 19.5, 14.5, depth.data()}, pose(1, 0, 1.5, 0), T_SC);
  EXPECT_EQ(map.memory_bytes(), map.memory_bytes(0) + map.memory_bytes(1));
}

TEST(SubmapCollection, ACameraPoseOutsideTheKeySpaceIsAnErrorNamingIt) {
  SubmapCollection map(SubmapperOptions{});
  map.add_keyframe(0, pose(0, 0, 1.5, 0));
  const std::vector<float> depth(4 * 3, 2.0f);
  const DepthImage image{4, 3, 3, 3, 1.5, 1, depth.data()};
  const Eigen::Isometry3d T_SC = rig::camera_mount({0.10, 0.0475, 0.0}, {0, 0, 0});
  Eigen::Isometry3d far_away = pose(5000, 0, 1.5, 0), not_finite = pose(0, 0, 1.5, 0);
  not_finite.translation().x() = std::numeric_limits<double>::quiet_NaN();
  for (const auto& T_WS : {far_away, not_finite}) {
    try {
      map.integrate(image, T_WS, T_SC);
      ADD_FAILURE() << "integrated a camera at " << T_WS.translation().transpose();
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), ::testing::HasSubstr("must be finite and within"));
    }
  }
  EXPECT_EQ(map.version(0), 0u);
}

TEST(SubmapCollection, IntegrateBeforeAnyKeyframeIsAnError) {
  SubmapCollection map(SubmapperOptions{});
  std::vector<float> depth(4, 1.0f);
  EXPECT_THROW(
      map.integrate({2, 2, 1, 1, 0.5, 0.5, depth.data()}, pose(0, 0, 0, 0), Eigen::Isometry3d::Identity()),
      std::logic_error);
}

// OctoMap itself, against its sample data: geb079.bt has 532,566 nodes in its header.
TEST(OctoMap, ReadsTheSampleMap) {
  const std::filesystem::path file =
      std::filesystem::path(CANOPY_SOURCE_DIR) / "../shared/data/octomap/geb079.bt";
  if (!std::filesystem::exists(file))
    GTEST_SKIP() << "reference data not found: " << file << " (../shared/data)";
  octomap::OcTree tree(0.1);
  ASSERT_TRUE(tree.readBinary(file.string()));
  EXPECT_EQ(tree.size(), 532566u);
  EXPECT_DOUBLE_EQ(tree.getResolution(), 0.08);
}

}  // namespace
}  // namespace canopy::submapper
