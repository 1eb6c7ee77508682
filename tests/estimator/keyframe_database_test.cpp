// The keyframe database: its inverted-index scores are the vocabulary's L1 scores, best
// first with ties by the older keyframe, filtered and cut as asked.
#include "canopy/estimator/slam/keyframe_database.hpp"

#include <gtest/gtest.h>

#include <random>

namespace canopy::estimator::slam {
namespace {

BowVector random_bow(std::mt19937_64& rng, int words) {
  BowVector v;
  for (int i = 0; i < words; ++i) v[static_cast<WordId>(rng() % 200)] += 1.0 + double(rng() % 100);
  double total = 0;
  for (const auto& [w, x] : v) total += x;
  for (auto& entry : v) entry.second /= total;
  return v;
}

TEST(KeyframeDatabase, ScoresAreTheVocabularysScores) {
  std::mt19937_64 rng(3);
  KeyframeDatabase db;
  std::vector<BowVector> bows;
  for (std::uint64_t k = 0; k < 50; ++k) {
    bows.push_back(random_bow(rng, 30));
    db.add(100 + k, bows.back());
  }
  const BowVector query = random_bow(rng, 30);
  const auto candidates = db.query(query, 50);
  ASSERT_FALSE(candidates.empty());
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    EXPECT_NEAR(candidates[i].score, Vocabulary::score(query, bows[candidates[i].keyframe - 100]), 1e-12);
    if (i > 0) {
      EXPECT_GE(candidates[i - 1].score, candidates[i].score);
    }
  }
  // Every keyframe sharing a word is a candidate, and only those.
  std::size_t sharing = 0;
  for (const BowVector& b : bows) sharing += Vocabulary::score(query, b) > 0;
  EXPECT_EQ(candidates.size(), sharing);
}

TEST(KeyframeDatabase, TiesGoToTheOlderKeyframeAndFiltersAndLimitsApply) {
  KeyframeDatabase db;
  const BowVector place{{1, 0.5}, {2, 0.5}};
  db.add(7, place);
  db.add(3, place);
  db.add(5, {{1, 0.25}, {9, 0.75}});
  db.add(8, {{40, 1.0}});  // shares nothing
  const auto all = db.query(place, 10);
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[0].keyframe, 3u);
  EXPECT_EQ(all[1].keyframe, 7u);
  EXPECT_DOUBLE_EQ(all[0].score, 1.0);
  EXPECT_EQ(all[2].keyframe, 5u);
  EXPECT_DOUBLE_EQ(all[2].score, 0.25);
  const auto newer = db.query(place, 10, [](std::uint64_t k) { return k > 4; });
  ASSERT_EQ(newer.size(), 2u);
  EXPECT_EQ(newer[0].keyframe, 7u);
  EXPECT_EQ(db.query(place, 1).size(), 1u);
  EXPECT_THROW(db.add(5, place), std::invalid_argument);
  EXPECT_EQ(db.size(), 4u);
}

}  // namespace
}  // namespace canopy::estimator::slam
