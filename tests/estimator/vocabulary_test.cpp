// The bag-of-binary-words vocabulary: deterministic training, TF-IDF vectors and their
// L1 score, recognition of a place seen again, and its file format's checks.
#include "canopy/estimator/slam/vocabulary.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <numeric>
#include <random>

#include "test_support.hpp"

namespace canopy::estimator::slam {
namespace {

using ::testing::HasSubstr;

Descriptor random_descriptor(std::mt19937_64& rng) {
  Descriptor d;
  for (auto& byte : d) byte = static_cast<std::uint8_t>(rng());
  return d;
}

Descriptor with_flipped_bits(Descriptor d, int bits, std::mt19937_64& rng) {
  for (int i = 0; i < bits; ++i) {
    const auto bit = rng() % 256;
    d[bit / 8] ^= std::uint8_t(1u << (bit % 8));
  }
  return d;
}

// Places made of appearance prototypes (a texture seen from anywhere nearby): each place
// shows 12 of 80 prototypes; a view of it is 10 samples of each, 12 of their 256 bits
// flipped (ORB's noise between views of one corner).
struct Places {
  std::vector<Descriptor> prototypes;
  std::vector<std::vector<int>> shown;
  explicit Places(int count, std::mt19937_64& rng) {
    for (int i = 0; i < 80; ++i) prototypes.push_back(random_descriptor(rng));
    for (int p = 0; p < count; ++p) {
      std::vector<int> all(prototypes.size());
      std::iota(all.begin(), all.end(), 0);
      std::shuffle(all.begin(), all.end(), rng);
      shown.emplace_back(all.begin(), all.begin() + 12);
    }
  }
  std::vector<Descriptor> view(int place, std::mt19937_64& rng) const {
    std::vector<Descriptor> v;
    for (int prototype : shown[place])
      for (int sample = 0; sample < 10; ++sample)
        v.push_back(with_flipped_bits(prototypes[prototype], 12, rng));
    return v;
  }
};

struct Training {
  Places places;
  std::vector<std::vector<Descriptor>> images;
  explicit Training(std::mt19937_64& rng) : places(20, rng) {
    for (int p = 0; p < 20; ++p) images.push_back(places.view(p, rng));
  }
};

TEST(Vocabulary, TrainsTheSameFileTwiceFromOneSeed) {
  std::mt19937_64 rng(7);
  const Training t(rng);
  test::TempDir dir;
  const std::string a = (dir.path() / "a.voc").string(), b = (dir.path() / "b.voc").string(),
                    c = (dir.path() / "c.voc").string();
  Vocabulary::train(t.images, {}).save(a);
  Vocabulary::train(t.images, {}).save(b);
  VocabularyOptions other_seed;
  other_seed.seed = 2;
  Vocabulary::train(t.images, other_seed).save(c);
  EXPECT_EQ(test::read_file(a), test::read_file(b));
  EXPECT_NE(test::read_file(a), test::read_file(c));
}

TEST(Vocabulary, HasAtMostKToTheLWordsAndMapsEqualDescriptorsToOneWord) {
  std::mt19937_64 rng(7);
  const Training t(rng);
  const Vocabulary v = Vocabulary::train(t.images, {});
  EXPECT_LE(v.size(), 6561u);  // 9⁴
  EXPECT_GE(v.size(), 80u);    // at least one word per prototype's cloud
  for (const auto& image : t.images)
    for (const Descriptor& d : image) {
      EXPECT_LT(v.word(d), v.size());
      EXPECT_EQ(v.word(d), v.word(Descriptor(d)));
    }
}

TEST(Vocabulary, VectorsAreL1NormalisedAndScoresLieInZeroToOne) {
  std::mt19937_64 rng(7);
  const Training t(rng);
  const Vocabulary v = Vocabulary::train(t.images, {});
  const BowVector a = v.transform(t.places.view(3, rng)), b = v.transform(t.places.view(4, rng));
  double sum = 0;
  for (const auto& [word, weight] : a) sum += weight;
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_NEAR(Vocabulary::score(a, a), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(Vocabulary::score(a, b), Vocabulary::score(b, a));
  EXPECT_GE(Vocabulary::score(a, b), 0.0);
  EXPECT_LT(Vocabulary::score(a, b), 1.0);
  EXPECT_EQ(Vocabulary::score(a, {}), 0.0);
}

// A new view of each place scores highest against the database's view of that place.
TEST(Vocabulary, RecognisesEachPlaceFromANewView) {
  std::mt19937_64 rng(7);
  const Training t(rng);
  const Vocabulary v = Vocabulary::train(t.images, {});
  std::vector<BowVector> database;
  for (int p = 0; p < 20; ++p) database.push_back(v.transform(t.places.view(p, rng)));
  double same = 0, other = 0;
  for (int p = 0; p < 20; ++p) {
    const BowVector query = v.transform(t.places.view(p, rng));
    int best = -1;
    double best_score = -1;
    for (int q = 0; q < 20; ++q) {
      const double s = Vocabulary::score(query, database[q]);
      (q == p ? same : other) += s;
      if (s > best_score) best = q, best_score = s;
    }
    EXPECT_EQ(best, p);
  }
  EXPECT_GT(same / 20, 3 * other / (20 * 19)) << "mean score of the same place against another's";
}

// A word that every training image has tells no place from another: weight 0.
TEST(Vocabulary, WordsInEveryImageWeighNothing) {
  std::mt19937_64 rng(7);
  Training t(rng);
  const Descriptor everywhere = random_descriptor(rng);
  for (auto& image : t.images) image.push_back(everywhere);
  const Vocabulary v = Vocabulary::train(t.images, {});
  EXPECT_EQ(v.weight(v.word(everywhere)), 0.0);
  EXPECT_TRUE(v.transform({everywhere}).empty());
}

TEST(Vocabulary, SavedAndLoadedGivesTheSameWordsAndWeights) {
  std::mt19937_64 rng(7);
  const Training t(rng);
  const Vocabulary trained = Vocabulary::train(t.images, {});
  test::TempDir dir;
  const std::string path = (dir.path() / "forest.voc").string();
  trained.save(path);
  const Vocabulary loaded = Vocabulary::load(path);
  ASSERT_EQ(loaded.size(), trained.size());
  EXPECT_EQ(loaded.branching(), 9);
  EXPECT_EQ(loaded.levels(), 4);
  const auto view = t.places.view(5, rng);
  EXPECT_EQ(loaded.transform(view), trained.transform(view));
}

TEST(Vocabulary, DamagedFilesAreClearErrors) {
  std::mt19937_64 rng(7);
  const Training t(rng);
  test::TempDir dir;
  const std::string path = (dir.path() / "forest.voc").string();
  Vocabulary::train(t.images, {}).save(path);
  const std::string bytes = test::read_file(path);
  auto load_error = [&](const std::string& content) {
    try {
      Vocabulary::load(dir.write("bad.voc", content));
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("loaded");
  };
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x10;
  EXPECT_THAT(load_error(flipped), HasSubstr("bad.voc: its CRC-32 does not match its content"));
  EXPECT_THAT(load_error(bytes.substr(0, bytes.size() - 100)), HasSubstr("CRC-32 does not match"));
  EXPECT_THAT(load_error("ply\nformat ascii 1.0\n"), HasSubstr("not a Canopy vocabulary"));
  EXPECT_THAT(load_error(bytes.substr(0, 10)), HasSubstr("truncated"));
  EXPECT_THROW(Vocabulary::load((dir.path() / "none.voc").string()), std::runtime_error);
}

TEST(Vocabulary, BadOptionsAndNoDescriptorsAreErrors) {
  VocabularyOptions o;
  o.branching = 1;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "VocabularyOptions: branching must be in [2, 64], got 1");
  EXPECT_THROW(Vocabulary::train({{Descriptor{}}}, o), std::invalid_argument);
  o = {};
  o.branching = 64;
  o.levels = 8;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("at most 1e7 words, got 64^8"));
  EXPECT_THROW(Vocabulary::train({{}, {}}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace canopy::estimator::slam
