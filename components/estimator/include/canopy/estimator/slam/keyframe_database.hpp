// The keyframes' bag-of-words vectors with an inverted index (word → keyframes that have
// it, as DBoW2's database): a query scores only the keyframes that share a word with it,
// with the vocabulary's L1 score, so it costs what the shared words cost, not what the
// database holds.
#pragma once

#include <cstdint>
#include <functional>
#include <unordered_map>
#include <vector>

#include "canopy/estimator/slam/vocabulary.hpp"

namespace canopy::estimator::slam {

struct PlaceCandidate {
  std::uint64_t keyframe = 0;
  double score = 0;  // Vocabulary::score with the query, in [0, 1]
};

class KeyframeDatabase {
 public:
  // Throws std::invalid_argument when `keyframe` is there already.
  void add(std::uint64_t keyframe, const BowVector& bow);
  std::size_t size() const { return keyframes_.size(); }
  // The `max_results` best-scoring keyframes that `eligible` accepts (all when it is
  // empty), best first, ties by the older (lower) id; keyframes sharing no word are not
  // candidates.
  std::vector<PlaceCandidate> query(const BowVector& bow, std::size_t max_results,
                                    const std::function<bool(std::uint64_t)>& eligible = {}) const;

 private:
  struct Posting {
    std::uint32_t index;  // into keyframes_
    double weight;
  };
  std::vector<std::uint64_t> keyframes_;  // in the order added
  std::unordered_map<std::uint64_t, std::uint32_t> index_of_;
  std::unordered_map<WordId, std::vector<Posting>> postings_;
};

}  // namespace canopy::estimator::slam
