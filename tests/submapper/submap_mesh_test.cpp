#include <gtest/gtest.h>

#include <cmath>

#include "canopy/sim/stereo_camera.hpp"
#include "canopy/sim/world.hpp"
#include "canopy/submapper/submap_collection.hpp"
#include "test_poses.hpp"

namespace canopy::submapper {
namespace {

using test::pose;

TEST(SubmapCollection, MeshOfAKnownCylinder) {
  sim::Forest forest;
  forest.options.size_m = 30;
  forest.trees = {{0, 0, 0.5, 10}};
  const sim::World world(forest);
  sim::StereoRig rig;
  rig.camera = {160, 120, 95, 95, 79.5, 59.5};
  SubmapCollection map(SubmapperOptions{});
  map.add_keyframe(0, pose(0, 0, 0, 0));
  std::vector<float> depth(160 * 120);
  std::vector<std::uint8_t> image(160 * 120);
  for (int k = 0; k < 12; ++k) {  // circle the trunk at 3 m, looking at it
    const double a = 2 * M_PI * k / 12;
    const Eigen::Isometry3d T_WS = pose(3 * std::cos(a), 3 * std::sin(a), 1.5, a + M_PI);
    sim::render_view(world, rig.camera, T_WS * rig.T_SC1, {}, image.data(), depth.data(), 1);
    map.integrate({160, 120, 95, 95, 79.5, 59.5, depth.data()}, T_WS, rig.T_SC1);
  }
  const TriangleMesh mesh = map.mesh_W(0);
  ASSERT_GT(mesh.triangles(), 500u);
  double sq = 0;
  std::size_t n = 0;
  for (const auto& v : mesh.vertices) {
    if (v.z() < 0.5 || v.z() > 2.5) continue;  // the trunk, not the ground
    const double e = std::hypot(v.x(), v.y()) - 0.5;
    sq += e * e;
    ++n;
  }
  ASSERT_GT(n, 300u);
  const double rmse = std::sqrt(sq / static_cast<double>(n));
  EXPECT_LT(rmse, 0.05) << "mesh RMSE to the true trunk surface: " << rmse << " m over " << n << " vertices";
  RecordProperty("mesh_rmse_m", std::to_string(rmse));
}

TEST(MeshPly, OneVertexLinePerCornerAndOneFaceLinePerTriangle) {
  TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const std::string ply = mesh_ply(mesh);
  EXPECT_NE(ply.find("element vertex 3\n"), std::string::npos);
  EXPECT_NE(ply.find("element face 1\n"), std::string::npos);
  EXPECT_NE(ply.find("1.00000 0.00000 0.00000\n"), std::string::npos);
  EXPECT_EQ(ply.substr(ply.size() - 8), "3 0 1 2\n");
}

}  // namespace
}  // namespace canopy::submapper
