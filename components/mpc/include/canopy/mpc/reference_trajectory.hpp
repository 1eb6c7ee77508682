// A time-parametrised reference (the planner's trajectory, possibly deformed by
// anchoring) sampled for the controllers: linear interpolation between states; before
// the start the first state, after the end the last position at rest (hover).
#pragma once

#include <cstdint>
#include <vector>

#include "canopy/mpc/linear_mpc.hpp"

namespace canopy::mpc {

struct TrajectorySample {
  double t = 0;  // [s] since the trajectory's start
  ReferencePoint point;
};

class ReferenceTrajectory {
 public:
  ReferenceTrajectory() = default;
  // `samples` in increasing t; `start_ns` is the time of t = 0.
  ReferenceTrajectory(std::int64_t start_ns, std::vector<TrajectorySample> samples);
  // A trajectory that holds one point (hover there).
  static ReferenceTrajectory hold(const ReferencePoint& point);

  bool empty() const { return samples_.empty(); }
  ReferencePoint at(std::int64_t time_ns) const;
  // horizon + 1 samples from `time_ns`, every `step_s`.
  std::vector<ReferencePoint> window(std::int64_t time_ns, int horizon, double step_s) const;

 private:
  std::int64_t start_ns_ = 0;
  std::vector<TrajectorySample> samples_;
};

}  // namespace canopy::mpc
