// The three anchoring strategies behind make_anchor, one per file.
#pragma once

#include <memory>

#include "canopy/anchor/trajectory_anchor.hpp"

namespace canopy::anchor {

// The planned trajectory unchanged (no adaptation).
std::unique_ptr<TrajectoryAnchor> make_no_anchor();
// The trajectory moved rigidly by the newest re-estimated state's correction.
std::unique_ptr<TrajectoryAnchor> make_rigid_anchor();
// Each reference state tied to its S nearest estimator states, deformed with them.
std::unique_ptr<TrajectoryAnchor> make_elastic_anchor(const AnchorOptions& options);

}  // namespace canopy::anchor
