// Trajectory anchoring (the paper's Section III-F, eqs. 2–4): when the estimator
// re-estimates states — above all on loop closure — the reference planned through the
// submaps must move and deform with them. Three strategies behind one interface:
//   none     the trajectory as planned (no adaptation);
//   rigid    the whole trajectory moved by the correction T_WS' · T_WS⁻¹ of the newest
//            re-estimated state known when it was planned (Liu et al. 2022);
//   elastic  each reference state j tied to its S nearest keyframes s, with
//            T_{S_s S_j} and inverse-distance weights summing to 1 over s; on every
//            update r_j' = Σ_s w_js T_WSs' r_SsSj, q_j' the weighted rotation average
//            of q_WSs' ⊗ q_SsSj, velocity and acceleration rotated by q_j' ⊗ q_j⁻¹.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "canopy/fields.hpp"

namespace canopy::anchor {

struct ReferenceState {
  double t = 0;                                                     // [s] since the trajectory's start
  Eigen::Vector3d position = Eigen::Vector3d::Zero();               // in W
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // q_WS
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();               // in W
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();           // in W
};

struct EstimatedState {
  std::uint64_t id = 0;
  Eigen::Isometry3d T_WS = Eigen::Isometry3d::Identity();
  bool keyframe = false;
};

// The estimator's latest estimates of its keyframes: the states it keeps, the ones submaps
// are anchored to and loop closures correct. Frames are no anchors: an estimator sends a
// frame once (a VIO re-estimates it for the few frames of its window) and never corrects
// it again, so a reference tied to frames would stay behind when a loop closure moves
// the vehicle's estimate and the submaps around it.
class EstimatorStates {
 public:
  // States already known as keyframes are updated whatever their flag in `changed`.
  void update(const std::vector<EstimatedState>& changed);
  const Eigen::Isometry3d* pose(std::uint64_t id) const;
  // Anchor candidates, by id: the known keyframes among `planned_in` (the keyframes whose
  // submaps a trajectory was checked in), or all known keyframes when none of them is.
  std::vector<std::uint64_t> candidates(const std::vector<std::uint64_t>& planned_in = {}) const;

 private:
  std::map<std::uint64_t, Eigen::Isometry3d> keyframes_;
};

enum class Strategy { none, rigid, elastic };
constexpr std::array<EnumName<Strategy>, 3> enum_names(Strategy) {
  return {{{Strategy::none, "none"}, {Strategy::rigid, "rigid"}, {Strategy::elastic, "elastic"}}};
}

struct AnchorOptions {
  Strategy strategy = Strategy::elastic;
  int neighbours = 4;            // S, for elastic
  double min_distance_m = 1e-3;  // guard of the inverse-distance weights (d → 0)
  bool IsValid(std::string* error) const;
  // The elastic strategy's fields (the strategy is the component's type).
  template <class Visit>
  void visit_fields(Visit&& visit) {
    visit(field("neighbours", neighbours, "S: estimator states each reference state is tied to",
                Bounds::range(1, 64)));
    visit(field("min_distance_m", min_distance_m, "guard of the inverse-distance weights [m]",
                Bounds::range(1e-9, 1)));
  }
};

// Inverse-distance weights summing to 1; a distance below `min_distance` counts as it.
std::vector<double> inverse_distance_weights(const std::vector<double>& distances, double min_distance);

class TrajectoryAnchor {
 public:
  virtual ~TrajectoryAnchor() = default;
  // A new trajectory, planned in the current estimates `states` and checked in the submaps
  // of the keyframes `planned_in` (the planner's K; empty: unknown). It is tied to those:
  // where the estimates of older keyframes disagree with them before a loop closure (a
  // first pass over the same place), they move differently when it closes.
  virtual void set_trajectory(std::vector<ReferenceState> trajectory, const EstimatorStates& states,
                              const std::vector<std::uint64_t>& planned_in) = 0;
  // The states changed (ids): re-deform. Returns whether the trajectory changed.
  virtual bool update(const EstimatorStates& states, const std::vector<std::uint64_t>& changed) = 0;
  const std::vector<ReferenceState>& trajectory() const { return current_; }

 protected:
  std::vector<ReferenceState> current_;
};

// Throws std::invalid_argument for invalid options.
std::unique_ptr<TrajectoryAnchor> make_anchor(const AnchorOptions& options);

}  // namespace canopy::anchor
