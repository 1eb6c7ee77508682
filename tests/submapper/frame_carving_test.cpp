#include "frame_carving.hpp"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <limits>
#include <set>

#include "canopy/sim/stereo_camera.hpp"
#include "canopy/sim/world.hpp"
#include "test_poses.hpp"

namespace canopy::submapper {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

Eigen::Vector3i key_of(std::uint64_t code) {
  std::uint16_t x, y, z;
  morton_decode(code, x, y, z);
  return {x, y, z};
}

// Camera looking along K's x from (0.05, 0.05, 0.05), the centre of a voxel at 0.1 m.
Eigen::Isometry3d forward_camera() {
  Eigen::Isometry3d T_KC = Eigen::Isometry3d::Identity();
  T_KC.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // C's z along K's x, C's x along -y
  T_KC.translation() = Eigen::Vector3d(0.05, 0.05, 0.05);
  return T_KC;
}

TEST(MortonCode, RoundTripsAndOrdersByTheOctreesChildIndex) {
  std::uint16_t x, y, z;
  morton_decode(morton_code(40000, 123, 65535), x, y, z);
  EXPECT_EQ(x, 40000);
  EXPECT_EQ(y, 123);
  EXPECT_EQ(z, 65535);
  // The top level's bit of x, y, z is the root's child index 1, 2, 4 (OctoMap's).
  EXPECT_EQ(morton_code(0x8000, 0, 0) >> 45, 1u);
  EXPECT_EQ(morton_code(0, 0x8000, 0) >> 45, 2u);
  EXPECT_EQ(morton_code(0, 0, 0x8000) >> 45, 4u);
  EXPECT_LT(morton_code(0x7fff, 0x7fff, 0x7fff), morton_code(0x8000, 0, 0));
}

TEST(CarveFrame, OneRayHitsItsEndAndFreesTheVoxelsBefore) {
  const float depth = 1.0f;
  const DepthImage image{1, 1, 100, 100, 0, 0, &depth};
  const FrameEvidence e = FrameCarver().carve(image, forward_camera(), 6.5, 0.1, 1, true);
  EXPECT_EQ(e.points, 1u);
  ASSERT_EQ(e.occupied.size(), 1u);
  EXPECT_EQ(key_of(e.occupied[0]), Eigen::Vector3i(32768 + 10, 32768, 32768));  // x = 1.05 m
  ASSERT_EQ(e.free.size(), 10u);  // the camera's voxel and the nine up to the surface
  for (std::size_t i = 0; i < e.free.size(); ++i)
    EXPECT_EQ(key_of(e.free[i]), Eigen::Vector3i(32768 + static_cast<int>(i), 32768, 32768));
}

TEST(CarveFrame, NothingInRangeFreesTheRayUpToTheRangeAndHitsNothing) {
  const float depth = kInf;
  const DepthImage image{1, 1, 100, 100, 0, 0, &depth};
  const FrameEvidence e = FrameCarver().carve(image, forward_camera(), 2.0, 0.1, 1, true);
  EXPECT_EQ(e.points, 1u);
  EXPECT_TRUE(e.occupied.empty());
  ASSERT_EQ(e.free.size(), 20u);  // up to, not including, the voxel at 2.05 m
  EXPECT_EQ(key_of(e.free.back()), Eigen::Vector3i(32768 + 19, 32768, 32768));
}

TEST(CarveFrame, InvalidPixelsAreSkippedAndFarSurfacesAreNotHit) {
  // NaN and 0 carry nothing; a surface 3 m away with a 2 m range only frees the ray.
  const float depth[3] = {std::numeric_limits<float>::quiet_NaN(), 0.0f, 3.0f};
  const DepthImage image{3, 1, 100, 100, 2, 0, depth};
  const FrameEvidence e = FrameCarver().carve(image, forward_camera(), 2.0, 0.1, 1, true);
  EXPECT_EQ(e.points, 1u);
  EXPECT_TRUE(e.occupied.empty());
  EXPECT_EQ(e.free.size(), 20u);
}

TEST(CarveFrame, AHitVoxelIsNeverAlsoFree) {
  // Two rays: one ends in a voxel the other passes through.
  const float depth[2] = {0.55f, 2.0f};
  const DepthImage image{2, 1, 1000, 1000, 1, 0, depth};  // nearly parallel rays
  const FrameEvidence e = FrameCarver().carve(image, forward_camera(), 6.5, 0.1, 1, true);
  const std::set<std::uint64_t> occupied(e.occupied.begin(), e.occupied.end());
  EXPECT_EQ(occupied.size(), 2u);
  for (const auto code : e.free) EXPECT_FALSE(occupied.contains(code));
  EXPECT_TRUE(std::is_sorted(e.free.begin(), e.free.end()));
}

// A carver's bitsets carry nothing from one frame into the next.
TEST(CarveFrame, ACarverReusedGivesWhatAFreshOneGives) {
  const float near[2] = {0.55f, 2.0f}, far[2] = {kInf, 1.2f};
  const DepthImage first{2, 1, 1000, 1000, 1, 0, near}, second{2, 1, 50, 50, 1, 0, far};
  Eigen::Isometry3d moved = forward_camera();
  moved.translation().y() += 0.35;
  FrameCarver reused;
  reused.carve(first, forward_camera(), 6.5, 0.1, 1, true);
  const FrameEvidence again = reused.carve(second, moved, 6.5, 0.1, 1, true);
  const FrameEvidence fresh = FrameCarver().carve(second, moved, 6.5, 0.1, 1, true);
  EXPECT_EQ(again.occupied, fresh.occupied);
  EXPECT_EQ(again.free, fresh.free);
  EXPECT_EQ(again.points, 2u);
}

// A rendered forest frame against OctoMap's own discretized scan insertion (computeUpdate):
// the same hit voxels, and the same free ones but for rays that ties round differently.
TEST(CarveFrame, AgreesWithOctoMapsScanInsertion) {
  const sim::World world(sim::generate_forest({}));
  const sim::StereoRig rig;
  const auto& cam = rig.camera;
  std::vector<float> depth(static_cast<std::size_t>(cam.width) * cam.height);
  std::vector<std::uint8_t> image(depth.size());
  const Eigen::Isometry3d T_KC = test::pose(0.3, 0.2, 1.5, 0.4) * rig.T_SC1;
  sim::render_view(world, cam, T_KC, {}, image.data(), depth.data(), 1);
  const double range = 6.5;
  FrameCarver carver;
  const FrameEvidence& e = carver.carve({cam.width, cam.height, cam.fx, cam.fy, cam.cx, cam.cy, depth.data()},
                                        T_KC, range, 0.1, 2, true);

  octomap::OcTree tree(0.1);
  octomap::Pointcloud cloud;
  for (int v = 0; v < cam.height; v += 2) {
    for (int u = 0; u < cam.width; u += 2) {
      float z = depth[static_cast<std::size_t>(v) * cam.width + u];
      if (!(z > 0)) continue;
      if (z > range) z = static_cast<float>(2 * range);
      const Eigen::Vector3d p =
          T_KC * Eigen::Vector3d((u - cam.cx) / cam.fx * z, (v - cam.cy) / cam.fy * z, z);
      cloud.push_back(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
    }
  }
  octomap::KeySet free_ref, occupied_ref;
  const Eigen::Vector3d o = T_KC.translation();
  tree.computeDiscreteUpdate(cloud, octomap::point3d(o.x(), o.y(), o.z()), free_ref, occupied_ref, range);
  const auto to_code = [](const octomap::OcTreeKey& k) { return morton_code(k[0], k[1], k[2]); };
  // OctoMap keys single-precision points: a point on a voxel's face may round the other way.
  const std::set<std::uint64_t> occupied(e.occupied.begin(), e.occupied.end());
  std::size_t common_occupied = 0;
  for (const auto& k : occupied_ref) common_occupied += occupied.contains(to_code(k));
  EXPECT_GT(occupied.size(), 1000u);
  EXPECT_GE(common_occupied + occupied.size() / 500, std::max(occupied.size(), occupied_ref.size()));

  std::set<std::uint64_t> free(e.free.begin(), e.free.end());
  std::size_t common = 0;
  for (const auto& k : free_ref) common += free.contains(to_code(k));
  const double jaccard =
      static_cast<double>(common) / static_cast<double>(free.size() + free_ref.size() - common);
  EXPECT_GT(jaccard, 0.97) << free.size() << " free voxels here, " << free_ref.size() << " by OctoMap";
}

}  // namespace
}  // namespace canopy::submapper
