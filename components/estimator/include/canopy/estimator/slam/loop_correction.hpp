// The closed-form correction a verified loop applies before any optimisation (OKVIS2's
// first step): the chain of states from the revisited keyframe (held fixed) to the
// current one is bent so that the current state lands where the loop measured it — the
// yaw error spread evenly over the states, each step of the path turned by the
// share it has reached, and the remaining position error spread by distance travelled.
// Only yaw and position are corrected, the four directions visual-inertial odometry
// drifts in; roll and pitch, which gravity makes observable, stay the estimator's (the
// loop's own noise there, about a degree, would otherwise bend the whole chain about a
// horizontal axis on every loop). A loop whose error exceeds what drift can explain over
// the distance travelled is refused: a false loop would otherwise tear the map apart.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <string>
#include <vector>

#include "canopy/fields.hpp"

namespace canopy::estimator::slam {

struct LoopCorrectionOptions {
  // The drift a loop may correct: this fraction of the distance travelled since the
  // revisited keyframe (and at least min_position_m), and this heading per metre.
  double max_drift_fraction = 0.05;
  double min_position_m = 0.3;
  double max_rotation_deg_per_m = 0.2;
  double min_rotation_deg = 2.0;
  // The budget after travelling distance_m.
  double position_budget_m(double distance_m) const {
    return std::max(min_position_m, max_drift_fraction * distance_m);
  }
  double rotation_budget_deg(double distance_m) const {
    return std::max(min_rotation_deg, max_rotation_deg_per_m * distance_m);
  }
  bool IsValid(std::string* error) const;
  template <class Visit>
  void visit_fields(Visit&& visit) {
    visit(field("max_drift_fraction", max_drift_fraction,
                "loop error a loop may correct, as a fraction of the distance since the revisited keyframe",
                Bounds::range(0, 1)));
    visit(field("min_position_m", min_position_m, "loop position error always allowed [m]",
                Bounds::range(0, 100)));
    visit(field("max_rotation_deg_per_m", max_rotation_deg_per_m,
                "loop rotation error allowed per metre [deg/m]", Bounds::range(0, 10)));
    visit(field("min_rotation_deg", min_rotation_deg, "loop rotation error always allowed [deg]",
                Bounds::range(0, 180)));
  }
};

struct LoopCorrection {
  bool accepted = false;
  std::string refusal;                   // why not, in words (empty when accepted)
  std::vector<Eigen::Isometry3d> chain;  // the corrected states (when accepted)
  double position_error_m = 0, rotation_error_deg = 0, distance_m = 0;  // rotation: the yaw error
};

// `chain`: the states' poses T_WS from the revisited keyframe (first, fixed) to the
// current state (last), in the order flown; `T_WS_current`: where the loop puts the
// current state (its position and yaw are taken). Throws std::invalid_argument for a
// chain of fewer than two states or invalid options.
LoopCorrection correct_loop(const std::vector<Eigen::Isometry3d>& chain,
                            const Eigen::Isometry3d& T_WS_current, const LoopCorrectionOptions& options);

}  // namespace canopy::estimator::slam
