#include "canopy/eval/mesh.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include "test_support.hpp"

namespace canopy::eval {
namespace {

// A UV sphere; with `upper_only` just the vertices and triangles with z ≥ 0.
Mesh sphere(double radius, const Eigen::Vector3d& centre, int rings = 32, int segments = 64,
            bool upper_only = false) {
  Mesh m;
  for (int r = 0; r <= rings; ++r) {
    const double polar = std::numbers::pi * r / rings;
    for (int s = 0; s < segments; ++s) {
      const double azimuth = 2 * std::numbers::pi * s / segments;
      m.vertices.push_back(centre + radius * Eigen::Vector3d(std::sin(polar) * std::cos(azimuth),
                                                             std::sin(polar) * std::sin(azimuth),
                                                             std::cos(polar)));
    }
  }
  for (int r = 0; r < rings; ++r) {
    if (upper_only && r >= rings / 2) break;
    for (int s = 0; s < segments; ++s) {
      const int a = r * segments + s, b = r * segments + (s + 1) % segments, c = a + segments,
                d = b + segments;
      m.triangles.push_back({a, c, b});
      m.triangles.push_back({b, c, d});
    }
  }
  if (upper_only) m.vertices.resize(static_cast<std::size_t>(rings / 2 + 1) * segments);
  return m;
}

std::string ply(const Mesh& m) {
  std::ostringstream out;
  out << "ply\nformat ascii 1.0\nelement vertex " << m.vertices.size()
      << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << m.triangles.size()
      << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& v : m.vertices) out << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
  for (const auto& t : m.triangles) out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  return out.str();
}

TEST(MeshQuality, ASphereAgainstItselfIsExactAndComplete) {
  const Mesh s = sphere(2.0, Eigen::Vector3d::Zero());
  const auto q = mesh_quality(s, s);
  EXPECT_LT(q.accuracy_rmse_m, 1e-6);
  EXPECT_DOUBLE_EQ(q.completeness_0_2, 1.0);
  EXPECT_DOUBLE_EQ(q.completeness_0_5, 1.0);
}

// A concentric sphere 0.1 m larger: every reconstructed point is 0.1 m off (up to the
// reference sampling), and the whole reference is within 0.2 m.
TEST(MeshQuality, AnOffsetSphereHasThatAccuracy) {
  const auto q =
      mesh_quality(sphere(2.0, Eigen::Vector3d::Zero()), sphere(2.1, Eigen::Vector3d::Zero()), 0.02);
  EXPECT_NEAR(q.accuracy_rmse_m, 0.1, 0.003);
  EXPECT_DOUBLE_EQ(q.completeness_0_2, 1.0);
  // 0.3 m larger: nothing within 0.2 m, everything within 0.5 m.
  const auto far = mesh_quality(sphere(2.0, Eigen::Vector3d::Zero()), sphere(2.3, Eigen::Vector3d::Zero()));
  EXPECT_EQ(far.completeness_0_2, 0.0);
  EXPECT_DOUBLE_EQ(far.completeness_0_5, 1.0);
}

// Half a sphere reconstructed: about half of the reference surface is complete (the
// area within 0.2 m of the equator adds a band of 0.2 / 2 = 10 % of a hemisphere's height).
TEST(MeshQuality, AHalfReconstructionIsHalfComplete) {
  const auto q =
      mesh_quality(sphere(2.0, Eigen::Vector3d::Zero()), sphere(2.0, Eigen::Vector3d::Zero(), 32, 64, true));
  EXPECT_GT(q.completeness_0_2, 0.5);
  EXPECT_LT(q.completeness_0_2, 0.6);
  EXPECT_LT(q.accuracy_rmse_m, 0.01);
}

// Only the region counts: the upper half of a sphere against its upper half is complete
// when the region is the upper half space, and the lower hemisphere cannot spoil accuracy.
TEST(MeshQuality, TheRegionLimitsBothMeshes) {
  Box upper;
  upper.min = {-10, -10, 0.0};
  upper.max = {10, 10, 10};
  const Mesh whole = sphere(2.0, Eigen::Vector3d::Zero());
  const Mesh half = sphere(2.0, Eigen::Vector3d::Zero(), 32, 64, true);
  const auto q = mesh_quality(whole, half, 0.05, upper);
  EXPECT_DOUBLE_EQ(q.completeness_0_2, 1.0);
  EXPECT_LT(q.accuracy_rmse_m, 0.01);
  Box nowhere;
  nowhere.min = {50, 50, 50};
  nowhere.max = {51, 51, 51};
  EXPECT_THROW(mesh_quality(whole, half, 0.05, nowhere), std::invalid_argument);
}

// A mesh written face by face repeats its corners: each counts once.
TEST(DistinctVertices, WeldsRepeatedCorners) {
  Mesh soup;
  soup.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  soup.triangles = {{0, 1, 2}, {3, 5, 4}};
  EXPECT_EQ(distinct_vertices(soup).size(), 4u);
  Box left;
  left.max = {0.5, 10, 10};
  EXPECT_EQ(distinct_vertices(soup, left).size(), 2u);
}

TEST(ReadPly, ReadsWhatItWritesAndNamesErrors) {
  test::TempDir dir;
  const Mesh s = sphere(1.0, {1, 2, 3}, 8, 16);
  const Mesh back = read_ply(dir.write("s.ply", ply(s)));
  EXPECT_EQ(back.vertices.size(), s.vertices.size());
  EXPECT_EQ(back.triangles.size(), s.triangles.size());
  EXPECT_THROW(read_ply((dir.path() / "missing.ply").string()), std::invalid_argument);
  const std::string bad = dir.write(
      "bad.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\nelement face 1\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
  try {
    read_ply(bad);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bad.ply:9: vertex index out of range"), std::string::npos)
        << e.what();
  }
}

TEST(CanopyEval, MeshPrintsOneJsonObject) {
  test::TempDir dir;
  const auto r =
      test::run_program(CANOPY_EVAL,
                        {"mesh", "--ref", dir.write("a.ply", ply(sphere(2.0, Eigen::Vector3d::Zero()))),
                         "--rec", dir.write("b.ply", ply(sphere(2.1, Eigen::Vector3d::Zero()))), "--json"},
                        {});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("{\"rmse\":0.09999", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("\"completeness_0.2\":1,"), std::string::npos) << r.out;
}

TEST(CanopyEval, MeshRegionIsCheckedAndUsed) {
  test::TempDir dir;
  const auto ref = dir.write("a.ply", ply(sphere(2.0, Eigen::Vector3d::Zero())));
  const auto rec = dir.write("b.ply", ply(sphere(2.0, Eigen::Vector3d::Zero(), 32, 64, true)));
  const auto r = test::run_program(
      CANOPY_EVAL, {"mesh", "--ref", ref, "--rec", rec, "--region", "-9,-9,0,9,9,9", "--json"}, {});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"completeness_0.2\":1,"), std::string::npos) << r.out;
  const auto bad =
      test::run_program(CANOPY_EVAL, {"mesh", "--ref", ref, "--rec", rec, "--region", "1,2,3"}, {});
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("--region expects xmin,ymin,zmin,xmax,ymax,zmax"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace canopy::eval
