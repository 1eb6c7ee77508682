#include "canopy/planner/submap_space.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace canopy::planner {

bool SubmapSpaceOptions::IsValid(std::string* error) const {
  if (!(robot_radius_m > 0))
    return invalid(error, "SubmapSpaceOptions: robot_radius_m must be > 0, got ", robot_radius_m);
  if (!(check_step_m > 0))
    return invalid(error, "SubmapSpaceOptions: check_step_m must be > 0, got ", check_step_m);
  if (!(vehicle_zone_m >= 0))
    return invalid(error, "SubmapSpaceOptions: vehicle_zone_m must be >= 0, got ", vehicle_zone_m);
  return true;
}

double SubmapSpaceOptions::clearance_m() const {
  return std::sqrt(robot_radius_m * robot_radius_m + 0.25 * check_step_m * check_step_m);
}

SubmapSpace::SubmapSpace(const SubmapSpaceOptions& options) : options_(options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
}

void SubmapSpace::set_submap(std::uint64_t id, std::uint64_t anchor_state, std::uint32_t version,
                             const Eigen::Isometry3d& T_WK, std::string_view octomap_binary,
                             double resolution_m) {
  if (has(id, version)) {
    set_pose(id, T_WK);
    return;
  }
  store(id, anchor_state, version, T_WK,
        FreeSpaceGrid::from_octomap_binary(octomap_binary, resolution_m, options_.clearance_m()));
}

void SubmapSpace::set_submap(std::uint64_t id, std::uint64_t anchor_state, std::uint32_t version,
                             const Eigen::Isometry3d& T_WK, const FreeSpaceGrid::DenseVoxels& voxels) {
  store(id, anchor_state, version, T_WK, FreeSpaceGrid::from_voxels(voxels, options_.clearance_m()));
}

void SubmapSpace::store(std::uint64_t id, std::uint64_t anchor_state, std::uint32_t version,
                        const Eigen::Isometry3d& T_WK, FreeSpaceGrid grid) {
  Entry& entry = submaps_[id];
  entry.anchor_state = anchor_state;
  entry.version = version;
  entry.T_WK = T_WK;
  entry.T_KW = T_WK.inverse();
  entry.grid = std::make_shared<const FreeSpaceGrid>(std::move(grid));
  refresh_active();
}

bool SubmapSpace::has(std::uint64_t id, std::uint32_t version) const {
  const auto it = submaps_.find(id);
  return it != submaps_.end() && it->second.version == version;
}

bool SubmapSpace::set_pose(std::uint64_t id, const Eigen::Isometry3d& T_WK) {
  const auto it = submaps_.find(id);
  if (it == submaps_.end() || it->second.T_WK.matrix() == T_WK.matrix()) return false;
  it->second.T_WK = T_WK;
  it->second.T_KW = T_WK.inverse();
  return true;
}

void SubmapSpace::select(const std::vector<std::uint64_t>& ids) {
  selected_ = ids;
  select_all_ = false;
  refresh_active();
}

void SubmapSpace::refresh_active() {
  if (select_all_) {
    selected_.clear();
    for (const auto& [id, entry] : submaps_) selected_.push_back(id);
  }
  active_.clear();
  for (auto it = submaps_.rbegin(); it != submaps_.rend(); ++it)  // newest first
    if (std::find(selected_.begin(), selected_.end(), it->first) != selected_.end())
      active_.push_back(&it->second);
}

std::map<std::uint64_t, std::uint64_t> SubmapSpace::anchors() const {
  std::map<std::uint64_t, std::uint64_t> out;
  for (const auto& [id, entry] : submaps_) out[id] = entry.anchor_state;
  return out;
}

bool SubmapSpace::safe_in_selected(const Eigen::Vector3d& p_W) const {
  return std::any_of(active_.begin(), active_.end(),
                     [&](const Entry* e) { return e->grid->safe(e->T_KW * p_W); });
}

bool SubmapSpace::unobstructed_in_selected(const Eigen::Vector3d& p_W) const {
  return std::all_of(active_.begin(), active_.end(),
                     [&](const Entry* e) { return e->grid->unobstructed(e->T_KW * p_W); });
}

bool SubmapSpace::free_outvotes_obstacles(const Eigen::Vector3d& p_W) const {
  int free = 0, obstructed = 0;
  for (const Entry* e : active_) {
    const Eigen::Vector3d p_K = e->T_KW * p_W;
    if (e->grid->safe(p_K))
      ++free;
    else if (!e->grid->unobstructed(p_K))
      ++obstructed;
  }
  return free > obstructed;
}

std::optional<bool> SubmapSpace::newest_observation(const Eigen::Vector3d& p_W) const {
  for (const Entry* e : active_) {
    const Eigen::Vector3d p_K = e->T_KW * p_W;
    if (e->grid->safe(p_K)) return true;
    if (!e->grid->unobstructed(p_K)) return false;
  }
  return std::nullopt;
}

bool SubmapSpace::point_valid(const Eigen::Vector3d& p_W) const {
  if (!p_W.allFinite()) return false;
  const bool in_vehicle_zone = (p_W - vehicle_W_).norm() <= options_.vehicle_zone_m;
  if (options_.conflict_rule == ConflictRule::newest) {
    const std::optional<bool> seen = newest_observation(p_W);
    return seen ? *seen : in_vehicle_zone;
  }
  if (safe_in_selected(p_W))
    return options_.conflict_rule == ConflictRule::any || free_outvotes_obstacles(p_W);
  return in_vehicle_zone && unobstructed_in_selected(p_W);
}

std::optional<Eigen::Vector3d> SubmapSpace::escape_point(const Eigen::Vector3d& from, double radius) const {
  if (active_.empty() || !from.allFinite()) return std::nullopt;
  const Entry* newest = active_.front();  // submap ids grow with time
  const double step = options_.check_step_m < 0.1 ? 0.1 : options_.check_step_m;
  const int n = static_cast<int>(radius / step);
  std::vector<Eigen::Vector3d> offsets;
  for (int x = -n; x <= n; ++x)
    for (int y = -n; y <= n; ++y)
      for (int z = -n; z <= n; ++z) {
        const Eigen::Vector3d d = step * Eigen::Vector3d(x, y, z);
        if (d.norm() <= radius) offsets.push_back(d);
      }
  std::sort(offsets.begin(), offsets.end(), [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return a.squaredNorm() < b.squaredNorm();
  });
  // The move may begin inside the margin around what the newest submap saw occupied
  // (the vehicle may be there already: the margin is the robot's radius plus up to a
  // voxel, wider than the body) but must leave it within robot_radius_m and not come
  // back; a move through an obstacle stays in it for the obstacle's width plus twice
  // the margin.
  auto moves_clear = [&](const Eigen::Vector3d& d) {
    const int samples = std::max(1, static_cast<int>(std::ceil(d.norm() / options_.check_step_m)));
    bool left_margin = false;
    for (int i = 0; i <= samples; ++i) {
      const Eigen::Vector3d step_d = d * (static_cast<double>(i) / samples);
      if (newest->grid->unobstructed(newest->T_KW * (from + step_d)))
        left_margin = true;
      else if (left_margin || step_d.norm() > options_.robot_radius_m)
        return false;
    }
    return true;
  };
  for (const Eigen::Vector3d& d : offsets)
    if (point_valid(from + d) && moves_clear(d)) return from + d;
  return std::nullopt;
}

bool SubmapSpace::segment_valid(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W) const {
  return segment_valid(a_W, b_W, nullptr);
}

bool SubmapSpace::segment_valid(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W,
                                double* last_valid) const {
  const double length = (b_W - a_W).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(length / options_.check_step_m)));
  for (int i = 0; i <= steps; ++i) {
    const double f = static_cast<double>(i) / steps;
    if (!point_valid(a_W + f * (b_W - a_W))) {
      if (last_valid != nullptr) *last_valid = std::max(0.0, static_cast<double>(i - 1) / steps);
      return false;
    }
  }
  if (last_valid != nullptr) *last_valid = 1.0;
  return true;
}

std::optional<Box> SubmapSpace::bounds() const {
  if (active_.empty()) return std::nullopt;
  Box box{Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()),
          Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity())};
  for (const Entry* e : active_) {
    const Eigen::Vector3d lo = e->grid->box_min(), hi = e->grid->box_max();
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d c((corner & 1) ? hi.x() : lo.x(), (corner & 2) ? hi.y() : lo.y(),
                              (corner & 4) ? hi.z() : lo.z());
      const Eigen::Vector3d w = e->T_WK * c;
      box.min = box.min.cwiseMin(w);
      box.max = box.max.cwiseMax(w);
    }
  }
  return box;
}

std::size_t SubmapSpace::memory_bytes() const {
  std::size_t bytes = 0;
  for (const auto& [id, entry] : submaps_) bytes += entry.grid->memory_bytes();
  return bytes;
}

}  // namespace canopy::planner
