// The estimator's keyframes as it last estimated them. Every update overwrites the
// estimates of the keyframes it carries, and a loop closure carries the past keyframes
// it moved, so at the end of a flight this is the trajectory a SLAM system finally
// believes — what its accuracy is measured on, beside the odometry it streamed while
// flying (which a later correction cannot change).
#pragma once

#include <cstdint>
#include <map>
#include <vector>

#include "canopy/recorder/tum_trajectory.hpp"

namespace canopy::recorder {

class KeyframeTrajectory {
 public:
  // A state of an estimator update: kept when it is a keyframe, its estimate replaced
  // when it was one before.
  void update(std::uint64_t id, bool keyframe, const PoseSample& pose);
  std::vector<PoseSample> samples() const;  // in time order
  std::size_t size() const { return by_id_.size(); }

 private:
  std::map<std::uint64_t, PoseSample> by_id_;
};

}  // namespace canopy::recorder
