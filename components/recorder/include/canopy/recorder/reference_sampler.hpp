// The reference as it was flown: at each estimator update the controller is asked to
// be where the current (anchored) reference trajectory is at that time. Sampling it
// there, update after update, records what was commanded at every moment — later
// plans and deformations never rewrite the past.
#pragma once

#include <optional>
#include <vector>

#include "canopy/recorder/tum_trajectory.hpp"

namespace canopy::recorder {

// The reference at time `t` from `states` (increasing t): linear in position, slerp in
// orientation, held at the ends (the controller holds the last state). Nothing when
// `states` is empty.
std::optional<PoseSample> sample_reference(const std::vector<PoseSample>& states, double t);

}  // namespace canopy::recorder
