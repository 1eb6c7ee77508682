#include <map>

#include "strategies.hpp"

namespace canopy::anchor {

namespace {

ReferenceState transformed(const ReferenceState& s, const Eigen::Isometry3d& correction) {
  ReferenceState out = s;
  const Eigen::Quaterniond rotation(correction.linear());
  out.position = correction * s.position;
  out.orientation = (rotation * s.orientation).normalized();
  out.velocity = rotation * s.velocity;
  out.acceleration = rotation * s.acceleration;
  return out;
}

class RigidAnchor final : public TrajectoryAnchor {
 public:
  void set_trajectory(std::vector<ReferenceState> trajectory, const EstimatorStates& states,
                      const std::vector<std::uint64_t>& planned_in) override {
    planned_ = std::move(trajectory);
    current_ = planned_;
    snapshot_.clear();
    for (const std::uint64_t id : states.candidates(planned_in)) snapshot_[id] = *states.pose(id);
  }

  bool update(const EstimatorStates& states, const std::vector<std::uint64_t>& changed) override {
    // The newest re-estimated state that was known when the trajectory was planned.
    std::uint64_t newest = 0;
    bool found = false;
    for (const std::uint64_t id : changed) {
      if (snapshot_.contains(id) && states.pose(id) != nullptr && (!found || id > newest)) {
        newest = id;
        found = true;
      }
    }
    if (!found) return false;
    const Eigen::Isometry3d correction = *states.pose(newest) * snapshot_.at(newest).inverse();
    for (std::size_t j = 0; j < planned_.size(); ++j) current_[j] = transformed(planned_[j], correction);
    return true;
  }

 private:
  std::vector<ReferenceState> planned_;
  std::map<std::uint64_t, Eigen::Isometry3d> snapshot_;
};

}  // namespace

std::unique_ptr<TrajectoryAnchor> make_rigid_anchor() { return std::make_unique<RigidAnchor>(); }

}  // namespace canopy::anchor
