#include "canopy/estimator/slam/keyframe_database.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace canopy::estimator::slam {

void KeyframeDatabase::add(std::uint64_t keyframe, const BowVector& bow) {
  const auto index = static_cast<std::uint32_t>(keyframes_.size());
  if (!index_of_.emplace(keyframe, index).second)
    throw std::invalid_argument("KeyframeDatabase::add: keyframe " + std::to_string(keyframe) +
                                " is there already");
  keyframes_.push_back(keyframe);
  for (const auto& [word, weight] : bow) postings_[word].push_back({index, weight});
}

std::vector<PlaceCandidate> KeyframeDatabase::query(
    const BowVector& bow, std::size_t max_results, const std::function<bool(std::uint64_t)>& eligible) const {
  // ½ Σ over shared words (|q| + |k| − |q − k|): Vocabulary::score, word by word in the
  // query's (sorted) order, so every keyframe's sum is added up in the same order.
  std::vector<double> sum(keyframes_.size(), 0.0);
  std::vector<std::uint32_t> touched;
  for (const auto& [word, q] : bow) {
    const auto postings = postings_.find(word);
    if (postings == postings_.end()) continue;
    for (const Posting& p : postings->second) {
      if (sum[p.index] == 0.0) touched.push_back(p.index);
      sum[p.index] += std::abs(q) + std::abs(p.weight) - std::abs(q - p.weight);
    }
  }
  std::vector<PlaceCandidate> candidates;
  for (std::uint32_t index : touched)
    if (sum[index] > 0 && (!eligible || eligible(keyframes_[index])))
      candidates.push_back({keyframes_[index], 0.5 * sum[index]});
  std::sort(candidates.begin(), candidates.end(), [](const PlaceCandidate& a, const PlaceCandidate& b) {
    return a.score != b.score ? a.score > b.score : a.keyframe < b.keyframe;
  });
  if (candidates.size() > max_results) candidates.resize(max_results);
  return candidates;
}

}  // namespace canopy::estimator::slam
