#include <algorithm>
#include <map>
#include <numeric>
#include <unordered_map>

#include "canopy/anchor/quaternion_average.hpp"
#include "strategies.hpp"

namespace canopy::anchor {

namespace {

class ElasticAnchor final : public TrajectoryAnchor {
 public:
  explicit ElasticAnchor(const AnchorOptions& options) : options_(options) {}

  void set_trajectory(std::vector<ReferenceState> trajectory, const EstimatorStates& states,
                      const std::vector<std::uint64_t>& planned_in) override {
    planned_ = std::move(trajectory);
    current_ = planned_;
    anchor_ids_.clear();
    anchor_index_.clear();
    ties_.clear();
    const std::vector<std::uint64_t> candidates = states.candidates(planned_in);
    if (candidates.empty()) return;
    std::vector<Eigen::Vector3d> positions;
    for (const std::uint64_t id : candidates) positions.push_back(states.pose(id)->translation());
    const std::size_t s_count = std::min<std::size_t>(options_.neighbours, candidates.size());
    std::map<std::uint64_t, std::uint32_t> index_of;
    std::vector<std::size_t> order(candidates.size());
    std::vector<double> distance(candidates.size());
    for (const ReferenceState& r : planned_) {
      for (std::size_t c = 0; c < candidates.size(); ++c) distance[c] = (positions[c] - r.position).norm();
      std::iota(order.begin(), order.end(), 0);
      std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(s_count), order.end(),
                        [&](std::size_t a, std::size_t b) { return distance[a] < distance[b]; });
      std::vector<double> nearest(s_count);
      for (std::size_t k = 0; k < s_count; ++k) nearest[k] = distance[order[k]];
      const std::vector<double> weights = inverse_distance_weights(nearest, options_.min_distance_m);
      for (std::size_t k = 0; k < s_count; ++k) {
        const std::uint64_t id = candidates[order[k]];
        const auto [it, inserted] = index_of.try_emplace(id, static_cast<std::uint32_t>(anchor_ids_.size()));
        if (inserted) anchor_ids_.push_back(id);
        const Eigen::Isometry3d T_SW = states.pose(id)->inverse();
        ties_.push_back(
            {it->second, weights[k], T_SW * r.position, Eigen::Quaterniond(T_SW.linear()) * r.orientation});
      }
    }
    neighbours_ = s_count;
    anchor_index_.clear();
    for (std::size_t a = 0; a < anchor_ids_.size(); ++a)
      anchor_index_[anchor_ids_[a]] = static_cast<std::uint32_t>(a);
    poses_.clear();
    rotations_.clear();
    for (const std::uint64_t id : anchor_ids_) {
      poses_.push_back(*states.pose(id));
      rotations_.emplace_back(poses_.back().linear());
    }
  }

  bool update(const EstimatorStates& states, const std::vector<std::uint64_t>& changed) override {
    bool moved = false;
    for (const std::uint64_t id : changed) {
      const auto it = anchor_index_.find(id);
      const Eigen::Isometry3d* pose = it == anchor_index_.end() ? nullptr : states.pose(id);
      if (pose == nullptr) continue;
      poses_[it->second] = *pose;
      rotations_[it->second] = Eigen::Quaterniond(pose->linear());
      moved = true;
    }
    if (!moved) return false;
    std::vector<Eigen::Quaterniond> q(neighbours_);
    std::vector<double> w(neighbours_);
    for (std::size_t j = 0; j < planned_.size(); ++j) {
      Eigen::Vector3d position = Eigen::Vector3d::Zero();
      for (std::size_t k = 0; k < neighbours_; ++k) {
        const Tie& tie = ties_[j * neighbours_ + k];
        position += tie.weight * (poses_[tie.anchor] * tie.r_SsSj);
        q[k] = rotations_[tie.anchor] * tie.q_SsSj;
        w[k] = tie.weight;
      }
      ReferenceState& out = current_[j];
      out.position = position;
      out.orientation = neighbours_ == 1 ? q[0].normalized() : average_rotation(q, w);
      const Eigen::Quaterniond change = out.orientation * planned_[j].orientation.conjugate();
      out.velocity = change * planned_[j].velocity;
      out.acceleration = change * planned_[j].acceleration;
    }
    return true;
  }

 private:
  struct Tie {
    std::uint32_t anchor;  // index into anchor_ids_
    double weight;
    Eigen::Vector3d r_SsSj;
    Eigen::Quaterniond q_SsSj;
  };
  AnchorOptions options_;
  std::vector<ReferenceState> planned_;
  std::vector<std::uint64_t> anchor_ids_;
  std::unordered_map<std::uint64_t, std::uint32_t> anchor_index_;  // id → index into anchor_ids_
  std::vector<Tie> ties_;                                          // neighbours_ per reference state
  std::size_t neighbours_ = 0;
  std::vector<Eigen::Isometry3d> poses_;
  std::vector<Eigen::Quaterniond> rotations_;
};

}  // namespace

std::unique_ptr<TrajectoryAnchor> make_elastic_anchor(const AnchorOptions& options) {
  return std::make_unique<ElasticAnchor>(options);
}

}  // namespace canopy::anchor
