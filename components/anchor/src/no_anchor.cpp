#include "strategies.hpp"

namespace canopy::anchor {

namespace {

class NoAnchor final : public TrajectoryAnchor {
 public:
  void set_trajectory(std::vector<ReferenceState> trajectory, const EstimatorStates&,
                      const std::vector<std::uint64_t>&) override {
    current_ = std::move(trajectory);
  }
  bool update(const EstimatorStates&, const std::vector<std::uint64_t>&) override { return false; }
};

}  // namespace

std::unique_ptr<TrajectoryAnchor> make_no_anchor() { return std::make_unique<NoAnchor>(); }

}  // namespace canopy::anchor
