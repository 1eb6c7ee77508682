#include "canopy/anchor/trajectory_anchor.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

#include "canopy/anchor/quaternion_average.hpp"

namespace canopy::anchor {

void EstimatorStates::update(const std::vector<EstimatedState>& changed) {
  for (const EstimatedState& s : changed) {
    const bool is_new = !poses_.contains(s.id);
    poses_[s.id] = s.T_WS;
    keyframe_[s.id] = keyframe_[s.id] || s.keyframe;
    if (is_new && !s.keyframe) recent_.push_back(s.id);
  }
  while (recent_.size() > recent_limit_) {  // old frames are forgotten; keyframes stay
    const std::uint64_t old = recent_.front();
    recent_.pop_front();
    if (!keyframe_[old]) {
      poses_.erase(old);
      keyframe_.erase(old);
    }
  }
}

const Eigen::Isometry3d* EstimatorStates::pose(std::uint64_t id) const {
  const auto it = poses_.find(id);
  return it == poses_.end() ? nullptr : &it->second;
}

std::vector<std::uint64_t> EstimatorStates::candidates() const {
  std::vector<std::uint64_t> ids;
  ids.reserve(poses_.size());
  for (const auto& [id, pose] : poses_) ids.push_back(id);
  return ids;
}

bool AnchorOptions::IsValid(std::string* error) const {
  if (neighbours < 1) return invalid(error, "AnchorOptions: neighbours (S) must be >= 1, got ", neighbours);
  if (!(min_distance_m > 0))
    return invalid(error, "AnchorOptions: min_distance_m must be > 0, got ", min_distance_m);
  return true;
}

std::vector<double> inverse_distance_weights(const std::vector<double>& distances, double min_distance) {
  std::vector<double> w(distances.size());
  double sum = 0;
  for (std::size_t i = 0; i < distances.size(); ++i) sum += w[i] = 1.0 / std::max(distances[i], min_distance);
  for (double& x : w) x /= sum;
  return w;
}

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

class NoAnchor final : public TrajectoryAnchor {
 public:
  void set_trajectory(std::vector<ReferenceState> trajectory, const EstimatorStates&) override {
    current_ = std::move(trajectory);
  }
  bool update(const EstimatorStates&, const std::vector<std::uint64_t>&) override { return false; }
};

class RigidAnchor final : public TrajectoryAnchor {
 public:
  void set_trajectory(std::vector<ReferenceState> trajectory, const EstimatorStates& states) override {
    planned_ = std::move(trajectory);
    current_ = planned_;
    snapshot_.clear();
    for (const std::uint64_t id : states.candidates()) snapshot_[id] = *states.pose(id);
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

class ElasticAnchor final : public TrajectoryAnchor {
 public:
  explicit ElasticAnchor(const AnchorOptions& options) : options_(options) {}

  void set_trajectory(std::vector<ReferenceState> trajectory, const EstimatorStates& states) override {
    planned_ = std::move(trajectory);
    current_ = planned_;
    anchor_ids_.clear();
    anchor_index_.clear();
    ties_.clear();
    const std::vector<std::uint64_t> candidates = states.candidates();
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

std::unique_ptr<TrajectoryAnchor> make_anchor(const AnchorOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  switch (options.strategy) {
    case Strategy::none:
      return std::make_unique<NoAnchor>();
    case Strategy::rigid:
      return std::make_unique<RigidAnchor>();
    case Strategy::elastic:
      return std::make_unique<ElasticAnchor>(options);
  }
  throw std::invalid_argument("make_anchor: unknown strategy");
}

}  // namespace canopy::anchor
