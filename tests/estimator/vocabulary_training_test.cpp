// canopy-vocab and the default vocabulary the build trains with it: the same bytes from
// the same arguments, and rendered places told apart in a forest it was not trained in.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "canopy/estimator/slam/vocabulary.hpp"
#include "canopy/sim/world.hpp"
#include "test_support.hpp"
#include "training_views.hpp"

namespace canopy::estimator::slam {
namespace {

TEST(VocabularyTraining, TheSameArgumentsWriteTheSameBytes) {
  test::TempDir dir;
  auto train = [&](const std::string& name, const std::string& first_seed) {
    const std::string path = (dir.path() / name).string();
    const auto r = test::run_program(CANOPY_VOCAB,
                                     {"--out", path, "--rig", test::forest_rig_file(), "--forests", "1",
                                      "--views", "4", "--levels", "2", "--first-seed", first_seed},
                                     {});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_THAT(r.err,
                ::testing::ContainsRegex("canopy-vocab: [0-9]+ words from [0-9]+ descriptors of 4 views"));
    return test::read_file(path);
  };
  const std::string a = train("a.voc", "9001"), b = train("b.voc", "9001"), c = train("c.voc", "9002");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  const auto bad =
      test::run_program(CANOPY_VOCAB, {"--out", (dir.path() / "d.voc").string(), "--levels", "0"}, {});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, ::testing::HasSubstr("levels must be in [1, 8], got 0"));
}

// Real texture beside the rendered: every 5th left image of the EuRoC slice (19 of 95).
TEST(VocabularyTraining, AddsEurocImagesWhenTheSliceIsHere) {
  const std::string slice = (test::euroc_slice() / "mav0").string();
  if (!std::filesystem::is_directory(slice)) GTEST_SKIP() << "reference data not found: " << slice;
  test::TempDir dir;
  const auto r =
      test::run_program(CANOPY_VOCAB,
                        {"--out", (dir.path() / "v.voc").string(), "--rig", test::forest_rig_file(),
                         "--forests", "1", "--views", "2", "--euroc", slice},
                        {});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, ::testing::HasSubstr("of 2 views in 1 forests and 19 EuRoC images"));
  const auto missing = test::run_program(
      CANOPY_VOCAB,
      {"--out", (dir.path() / "w.voc").string(), "--rig", test::forest_rig_file(), "--euroc", "/nowhere"},
      {});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_THAT(missing.err, ::testing::HasSubstr("/nowhere: not a folder"));
}

// Forest 77 (the training forests are 9001–9008): a view and a second one 0.3 m to the
// side, turned 5°, of each of 20 places; the second is looked up among the first views.
TEST(VocabularyTraining, TheDefaultVocabularyFindsRenderedPlacesAgain) {
  const Vocabulary vocabulary = Vocabulary::load(CANOPY_DEFAULT_VOCABULARY);
  EXPECT_EQ(vocabulary.levels(), 4);
  EXPECT_GT(vocabulary.size(), 5000u);  // of 9⁴ = 6561
  const vocab::ViewCamera camera(test::forest_rig_file());
  sim::ForestOptions options;
  options.seed = 77;
  options.size_m = 60;
  const sim::World world(sim::generate_forest(options));
  std::mt19937_64 rng(77);
  std::vector<Eigen::Isometry3d> places;
  std::vector<BowVector> database;
  for (int p = 0; p < 20; ++p) {
    places.push_back(vocab::free_pose(world.forest(), rng));
    database.push_back(vocabulary.transform(camera.describe(world, places.back(), 2 * std::uint64_t(p))));
  }
  int found = 0, in_top_3 = 0;
  for (int p = 0; p < 20; ++p) {
    Eigen::Isometry3d moved = places[p];
    moved.translation() += moved.linear() * Eigen::Vector3d(0, 0.3, 0);
    moved.linear() =
        moved.linear() * Eigen::AngleAxisd(5 * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const BowVector query = vocabulary.transform(camera.describe(world, moved, 2 * std::uint64_t(p) + 1));
    int better = 0;  // places scoring above the true one
    const double own = Vocabulary::score(query, database[p]);
    for (int q = 0; q < 20; ++q) better += q != p && Vocabulary::score(query, database[q]) > own;
    found += better == 0;
    in_top_3 += better < 3;
  }
  std::cout << "found " << found << " of 20 places first, " << in_top_3 << " in the top 3\n";
  EXPECT_GE(found, 17);     // 18 measured (729 words: 16)
  EXPECT_GE(in_top_3, 19);  // 20 measured
}

}  // namespace
}  // namespace canopy::estimator::slam
