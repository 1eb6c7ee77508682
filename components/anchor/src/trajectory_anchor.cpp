#include "canopy/anchor/trajectory_anchor.hpp"

#include <algorithm>
#include <stdexcept>

#include "strategies.hpp"

namespace canopy::anchor {

void EstimatorStates::update(const std::vector<EstimatedState>& changed) {
  for (const EstimatedState& s : changed) {
    if (s.keyframe) {
      keyframes_[s.id] = s.T_WS;
    } else if (const auto it = keyframes_.find(s.id); it != keyframes_.end()) {
      it->second = s.T_WS;
    }
  }
}

const Eigen::Isometry3d* EstimatorStates::pose(std::uint64_t id) const {
  const auto it = keyframes_.find(id);
  return it == keyframes_.end() ? nullptr : &it->second;
}

std::vector<std::uint64_t> EstimatorStates::candidates(const std::vector<std::uint64_t>& planned_in) const {
  std::vector<std::uint64_t> ids;
  for (const std::uint64_t id : planned_in) {
    if (keyframes_.contains(id)) ids.push_back(id);
  }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  if (!ids.empty()) return ids;
  ids.reserve(keyframes_.size());
  for (const auto& [id, pose] : keyframes_) ids.push_back(id);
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

std::unique_ptr<TrajectoryAnchor> make_anchor(const AnchorOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  switch (options.strategy) {
    case Strategy::none:
      return make_no_anchor();
    case Strategy::rigid:
      return make_rigid_anchor();
    case Strategy::elastic:
      return make_elastic_anchor(options);
  }
  throw std::invalid_argument("make_anchor: unknown strategy");
}

}  // namespace canopy::anchor
