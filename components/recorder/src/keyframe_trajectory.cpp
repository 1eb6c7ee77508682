#include "canopy/recorder/keyframe_trajectory.hpp"

#include <algorithm>

namespace canopy::recorder {

void KeyframeTrajectory::update(std::uint64_t id, bool keyframe, const PoseSample& pose) {
  const auto it = by_id_.find(id);
  if (it != by_id_.end()) {
    it->second = pose;
  } else if (keyframe) {
    by_id_.emplace(id, pose);
  }
}

std::vector<PoseSample> KeyframeTrajectory::samples() const {
  std::vector<PoseSample> samples;
  samples.reserve(by_id_.size());
  for (const auto& [id, pose] : by_id_) samples.push_back(pose);
  std::stable_sort(samples.begin(), samples.end(),
                   [](const PoseSample& a, const PoseSample& b) { return a.t < b.t; });
  return samples;
}

}  // namespace canopy::recorder
