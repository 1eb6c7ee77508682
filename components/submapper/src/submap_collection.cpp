#include "canopy/submapper/submap_collection.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "submap.hpp"

namespace canopy::submapper {

bool SubmapperOptions::IsValid(std::string* error) const {
  const auto fail = [error](const char* what, auto value) {
    return invalid(error, "SubmapperOptions: ", what, ", got ", value);
  };
  if (!(resolution_m > 0)) return fail("resolution_m must be > 0", resolution_m);
  if (!(max_range_m > 0)) return fail("max_range_m must be > 0", max_range_m);
  if (pixel_stride < 1) return fail("pixel_stride must be >= 1", pixel_stride);
  if (keyframes_per_submap < 1) return fail("keyframes_per_submap must be >= 1", keyframes_per_submap);
  return true;
}

Eigen::Isometry3d camera_in_submap(const Eigen::Isometry3d& T_WK, const Eigen::Isometry3d& T_WS,
                                   const Eigen::Isometry3d& T_SC) {
  return T_WK.inverse() * T_WS * T_SC;
}

SubmapCollection::SubmapCollection(const SubmapperOptions& options)
    : options_(options), carver_(std::make_unique<FrameCarver>()) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
}

SubmapCollection::~SubmapCollection() = default;

std::optional<std::size_t> SubmapCollection::add_keyframe(std::uint64_t state_id,
                                                          const Eigen::Isometry3d& T_WS) {
  const bool starts_submap = keyframes_ % static_cast<std::uint64_t>(options_.keyframes_per_submap) == 0;
  ++keyframes_;
  if (!starts_submap) return std::nullopt;
  if (!submaps_.empty()) submaps_.back()->frozen = true;
  submaps_.push_back(std::make_unique<Submap>(submaps_.size(), state_id, T_WS, options_.resolution_m));
  return submaps_.size() - 1;
}

std::vector<std::size_t> SubmapCollection::update_poses(
    const std::vector<std::pair<std::uint64_t, Eigen::Isometry3d>>& changed) {
  // Anchors are keyframe ids in increasing order: a binary search per changed state.
  std::vector<std::size_t> moved;
  for (const auto& [state, T_WS] : changed) {
    const auto it = std::lower_bound(
        submaps_.begin(), submaps_.end(), state,
        [](const std::unique_ptr<Submap>& s, std::uint64_t id) { return s->anchor_state < id; });
    if (it == submaps_.end() || (*it)->anchor_state != state) continue;
    (*it)->T_WK = T_WS;
    moved.push_back(static_cast<std::size_t>(it - submaps_.begin()));
  }
  return moved;
}

IntegrationReport SubmapCollection::integrate(const DepthImage& image, const Eigen::Isometry3d& T_WS,
                                              const Eigen::Isometry3d& T_SC) {
  if (submaps_.empty()) throw std::logic_error("SubmapCollection::integrate before the first keyframe");
  if (image.depth == nullptr || image.width <= 0 || image.height <= 0 || !(image.fx > 0) || !(image.fy > 0) ||
      !std::isfinite(image.fx) || !std::isfinite(image.fy) || !std::isfinite(image.cx) ||
      !std::isfinite(image.cy)) {
    throw std::invalid_argument(
        "SubmapCollection::integrate: empty image, or focal length not positive and finite, "
        "or principal point not finite");
  }
  const double range =
      image.max_range_m > 0 ? std::min(image.max_range_m, options_.max_range_m) : options_.max_range_m;
  if (!std::isfinite(range)) {
    throw std::invalid_argument(
        "SubmapCollection::integrate: the depth has no range and the collection's max_range_m is not finite: "
        "rays with no return cannot be cleared");
  }
  Submap& submap = *submaps_.back();
  const Eigen::Isometry3d T_KC = camera_in_submap(submap.T_WK, T_WS, T_SC);
  const double reach_m = key_space_reach_m(range, options_.resolution_m);
  if (!T_KC.matrix().allFinite() || T_KC.translation().cwiseAbs().maxCoeff() > reach_m) {
    std::ostringstream what;
    what << "SubmapCollection::integrate: the camera in submap " << submaps_.size() - 1 << " is at ("
         << T_KC.translation().transpose() << ") m: it must be finite and within " << reach_m
         << " m of the submap's keyframe on every axis (OctoMap's key space at " << options_.resolution_m
         << " m)";
    throw std::invalid_argument(what.str());
  }
  const FrameEvidence& evidence =
      carver_->carve(image, T_KC, range, options_.resolution_m, options_.pixel_stride, options_.discretize);
  submap.tree.apply(evidence);
  ++submap.version;
  return {evidence.points, submaps_.size() - 1, range};
}

std::size_t SubmapCollection::size() const { return submaps_.size(); }
std::uint64_t SubmapCollection::id(std::size_t i) const { return submaps_.at(i)->id; }
std::uint64_t SubmapCollection::anchor_state(std::size_t i) const { return submaps_.at(i)->anchor_state; }
const Eigen::Isometry3d& SubmapCollection::T_WK(std::size_t i) const { return submaps_.at(i)->T_WK; }
std::uint32_t SubmapCollection::version(std::size_t i) const { return submaps_.at(i)->version; }
bool SubmapCollection::frozen(std::size_t i) const { return submaps_.at(i)->frozen; }

std::optional<double> SubmapCollection::log_odds(std::size_t i, const Eigen::Vector3d& p_W) const {
  const Submap& s = *submaps_.at(i);
  const Eigen::Vector3d p_K = s.T_WK.inverse() * p_W;
  const octomap::OcTreeNode* node =
      s.tree.search(static_cast<double>(p_K.x()), static_cast<double>(p_K.y()), static_cast<double>(p_K.z()));
  if (node == nullptr) return std::nullopt;
  return node->getLogOdds();
}

bool SubmapCollection::observed_free(std::size_t i, const Eigen::Vector3d& p_W, double threshold) const {
  const auto value = log_odds(i, p_W);
  return value && *value < threshold;
}

bool SubmapCollection::occupied(std::size_t i, const Eigen::Vector3d& p_W) const {
  const auto value = log_odds(i, p_W);
  return value && *value > submaps_.at(i)->tree.getOccupancyThresLog();
}

std::optional<AlignedBox> SubmapCollection::bounds_W(std::size_t i) const {
  const Submap& s = *submaps_.at(i);
  if (s.tree.size() == 0) return std::nullopt;
  double x0, y0, z0, x1, y1, z1;
  s.tree.getMetricMin(x0, y0, z0);
  s.tree.getMetricMax(x1, y1, z1);
  AlignedBox box{Eigen::Vector3d::Constant(1e300), Eigen::Vector3d::Constant(-1e300)};
  for (int c = 0; c < 8; ++c) {  // the K-frame box's corners, in W
    const Eigen::Vector3d corner(c & 1 ? x1 : x0, c & 2 ? y1 : y0, c & 4 ? z1 : z0);
    const Eigen::Vector3d w = s.T_WK * corner;
    box.min = box.min.cwiseMin(w);
    box.max = box.max.cwiseMax(w);
  }
  return box;
}

std::vector<Eigen::Vector3d> SubmapCollection::occupied_voxels_W(std::size_t i) const {
  const Submap& s = *submaps_.at(i);
  std::vector<Eigen::Vector3d> centres;
  for (auto it = s.tree.begin_leafs(); it != s.tree.end_leafs(); ++it) {
    if (!s.tree.isNodeOccupied(*it)) continue;
    const octomap::point3d c = it.getCoordinate();
    centres.push_back(s.T_WK * Eigen::Vector3d(c.x(), c.y(), c.z()));
  }
  return centres;
}

std::size_t SubmapCollection::memory_bytes(std::size_t i) const {
  const Submap& s = *submaps_.at(i);
  if (!s.memory || s.memory->first != s.version) s.memory.emplace(s.version, s.tree.memoryUsage());
  return s.memory->second;
}

std::size_t SubmapCollection::memory_bytes() const {
  std::size_t total = 0;
  for (std::size_t i = 0; i < submaps_.size(); ++i) total += memory_bytes(i);
  return total;
}

std::string SubmapCollection::binary(std::size_t i) const {
  std::ostringstream out;
  submaps_.at(i)->tree.writeBinaryData(out);
  return out.str();
}

}  // namespace canopy::submapper
