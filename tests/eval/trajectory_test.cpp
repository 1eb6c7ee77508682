#include "canopy/eval/trajectory.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "test_support.hpp"

namespace canopy::eval {
namespace {

const std::filesystem::path kData = std::filesystem::path(CANOPY_SOURCE_DIR) / "../shared/data/trajectories";

// evo's published APE (translation, SE(3) Umeyama, no scale) for ORB-SLAM on KITTI 00.
TEST(AbsolutePositionError, MatchesEvoOnKitti00) {
  if (!std::filesystem::exists(kData / "KITTI_00_gt.txt"))
    GTEST_SKIP() << "reference data not found: " << kData << " (../shared/data)";
  const auto s = absolute_position_error(read_trajectory(kData / "KITTI_00_gt.txt", Format::kitti),
                                         read_trajectory(kData / "KITTI_00_ORB.txt", Format::kitti),
                                         Alignment::se3, 0.01);
  EXPECT_NEAR(s.rmse, 1.3034497, 1e-4);
  EXPECT_NEAR(s.mean, 1.1569971, 1e-4);
  EXPECT_NEAR(s.median, 1.0656248, 1e-4);
  EXPECT_NEAR(s.max, 3.5879491, 1e-4);
  EXPECT_EQ(s.n, 4541u);
}

// evo_ape tum --align, t_max_diff 0.01 s, on TUM fr2/desk.
TEST(AbsolutePositionError, MatchesEvoOnFr2DeskWithAssociation) {
  if (!std::filesystem::exists(kData / "fr2_desk_groundtruth.txt"))
    GTEST_SKIP() << "reference data not found: " << kData << " (../shared/data)";
  const auto s =
      absolute_position_error(read_trajectory(kData / "fr2_desk_groundtruth.txt", Format::tum),
                              read_trajectory(kData / "fr2_desk_ORB.txt", Format::tum), Alignment::se3, 0.01);
  EXPECT_NEAR(s.rmse, 0.008119, 1e-4);
  EXPECT_NEAR(s.mean, 0.007492, 1e-4);
  EXPECT_NEAR(s.max, 0.024300, 1e-4);
}

TEST(Umeyama, RecoversAKnownSimilarity) {
  std::mt19937_64 rng(2);
  std::normal_distribution<double> n(0, 3);
  Similarity truth;
  truth.rotation = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  truth.translation = Eigen::Vector3d(4, -1, 2);
  truth.scale = 1.7;
  std::vector<Eigen::Vector3d> est, ref;
  for (int i = 0; i < 50; ++i) {
    est.emplace_back(n(rng), n(rng), n(rng));
    ref.push_back(truth(est.back()));
  }
  const Similarity sim3 = umeyama(est, ref, true);
  EXPECT_NEAR(sim3.scale, 1.7, 1e-9);
  EXPECT_LT((sim3.rotation - truth.rotation).norm(), 1e-9);
  EXPECT_LT((sim3.translation - truth.translation).norm(), 1e-9);
  const Similarity se3 = umeyama(est, ref, false);
  EXPECT_EQ(se3.scale, 1.0);
  EXPECT_LT((se3.rotation - truth.rotation).norm(), 1e-9);  // the rotation does not depend on the scale
}

TEST(Associate, NearestWithinTheLimitFromTheShorterTrajectory) {
  Trajectory a, b;
  a.stamps = {0.0, 1.0, 2.0};
  b.stamps = {0.004, 0.5, 1.02, 1.995, 3.0};
  a.positions.resize(3);
  b.positions.resize(5);
  const auto pairs = associate(a, b, 0.01);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0], (std::pair<std::size_t, std::size_t>{0, 0}));
  EXPECT_EQ(pairs[1], (std::pair<std::size_t, std::size_t>{2, 3}));
  EXPECT_EQ(associate(b, a, 0.01)[1], (std::pair<std::size_t, std::size_t>{3, 2}));  // indices stay (b, a)
}

TEST(ReadTrajectory, MalformedLinesNameFileAndLine) {
  test::TempDir dir;
  const std::string path = dir.write("bad.txt", "# header\n0 1 2 3 0 0 0 1\n1 2 3\n");
  try {
    read_trajectory(path, Format::tum);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bad.txt:3: TUM needs 8 numbers"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_trajectory(dir.path() / "missing.txt", Format::tum), std::invalid_argument);
  EXPECT_THROW(parse_format("csv"), std::invalid_argument);
  const std::string euroc =
      dir.write("e.csv", "#timestamp [ns],p_x,p_y,p_z,q_w,q_x,q_y,q_z\n1000000000,1,2,3,1,0,0,0\n");
  const auto t = read_trajectory(euroc, Format::euroc);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_DOUBLE_EQ(t.stamps[0], 1.0);
  EXPECT_EQ(t.positions[0], Eigen::Vector3d(1, 2, 3));
}

TEST(CanopyEval, PrintsOneJsonObject) {
  if (!std::filesystem::exists(kData / "fr2_desk_groundtruth.txt"))
    GTEST_SKIP() << "reference data not found: " << kData << " (../shared/data)";
  const auto r = test::run_program(CANOPY_EVAL,
                                   {"ate", "--ref", (kData / "fr2_desk_groundtruth.txt").string(), "--est",
                                    (kData / "fr2_desk_ORB.txt").string(), "--format", "tum", "--json"},
                                   {});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("{\"rmse\":0.0081", 0), 0u) << r.out;
  const auto bad = test::run_program(CANOPY_EVAL, {"ate", "--ref", "x", "--est", "y", "--format", "csv"}, {});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("unknown trajectory format 'csv'"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace canopy::eval
