#include "canopy/submapper/submap_collection.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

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

std::string mesh_ply(const TriangleMesh& mesh) {
  std::ostringstream out;
  out << "ply\nformat ascii 1.0\ncomment Canopy reconstruction (submap meshes in W), metres\n"
      << "element vertex " << mesh.vertices.size()
      << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "element face " << mesh.triangles() << "\nproperty list uchar int vertex_indices\nend_header\n";
  out.precision(5);
  out << std::fixed;
  for (const auto& v : mesh.vertices) out << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
  for (std::size_t t = 0; t < mesh.triangles(); ++t)
    out << "3 " << 3 * t << ' ' << 3 * t + 1 << ' ' << 3 * t + 2 << '\n';
  return out.str();
}

Eigen::Isometry3d camera_in_submap(const Eigen::Isometry3d& T_WK, const Eigen::Isometry3d& T_WS,
                                   const Eigen::Isometry3d& T_SC) {
  return T_WK.inverse() * T_WS * T_SC;
}

struct SubmapCollection::Submap {
  Submap(std::uint64_t id_, std::uint64_t anchor, const Eigen::Isometry3d& pose, double resolution)
      : id(id_), anchor_state(anchor), T_WK(pose), tree(resolution) {}
  std::uint64_t id;
  std::uint64_t anchor_state;
  Eigen::Isometry3d T_WK;
  std::uint32_t version = 0;
  bool frozen = false;
  octomap::OcTree tree;
};

SubmapCollection::SubmapCollection(const SubmapperOptions& options) : options_(options) {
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
  if (image.depth == nullptr || image.width <= 0 || image.height <= 0 || !(image.fx > 0) || !(image.fy > 0)) {
    throw std::invalid_argument("SubmapCollection::integrate: empty image or non-positive focal length");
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
  const Eigen::Matrix3d R = T_KC.rotation();
  const Eigen::Vector3d t = T_KC.translation();
  octomap::Pointcloud cloud;
  const int stride = options_.pixel_stride;
  for (int v = 0; v < image.height; v += stride) {
    for (int u = 0; u < image.width; u += stride) {
      float z = image.depth[static_cast<std::size_t>(v) * image.width + u];
      if (!(z > 0)) continue;  // NaN (no measurement) too
      // Farther than the range (+Inf: nothing in range): the ray is free up to the range;
      // OctoMap truncates beams longer than max_range and marks no end point.
      if (z > range) z = static_cast<float>(2 * range);
      const Eigen::Vector3d p_C((u - image.cx) / image.fx * z, (v - image.cy) / image.fy * z, z);
      const Eigen::Vector3d p_K = R * p_C + t;
      cloud.push_back(static_cast<float>(p_K.x()), static_cast<float>(p_K.y()), static_cast<float>(p_K.z()));
    }
  }
  submap.tree.insertPointCloud(
      cloud,
      octomap::point3d(static_cast<float>(t.x()), static_cast<float>(t.y()), static_cast<float>(t.z())),
      range, false, options_.discretize);
  ++submap.version;
  return {cloud.size(), submaps_.size() - 1, range};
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

std::size_t SubmapCollection::memory_bytes(std::size_t i) const { return submaps_.at(i)->tree.memoryUsage(); }

std::size_t SubmapCollection::memory_bytes() const {
  std::size_t total = 0;
  for (const auto& s : submaps_) total += s->tree.memoryUsage();
  return total;
}

std::string SubmapCollection::binary(std::size_t i) const {
  std::ostringstream out;
  submaps_.at(i)->tree.writeBinaryData(out);
  return out.str();
}

}  // namespace canopy::submapper

namespace canopy::submapper {

namespace {

// Lattice key of a voxel centre (integer coordinates in units of the resolution).
std::uint64_t lattice_key(int x, int y, int z) {
  const auto u = [](int v) {
    return static_cast<std::uint64_t>(static_cast<std::uint32_t>(v + (1 << 20))) & 0x1fffff;
  };
  return u(x) | (u(y) << 21) | (u(z) << 42);
}

// The cube's six tetrahedra around its main diagonal (corner index = i + 2j + 4k).
constexpr std::array<std::array<int, 4>, 6> kTetrahedra = {
    {{0, 1, 3, 7}, {0, 3, 2, 7}, {0, 2, 6, 7}, {0, 6, 4, 7}, {0, 4, 5, 7}, {0, 5, 1, 7}}};

}  // namespace

TriangleMesh SubmapCollection::mesh_W(std::size_t i) const {
  const Submap& s = *submaps_.at(i);
  // Occupied +1, observed free −1, unobserved NaN; the iso-level near +1 puts the
  // surface at the occupied voxels' centres. (Interpolating raw log-odds instead would
  // place it by the amount of evidence — hits and misses clamp at different magnitudes —
  // about 0.6 voxel outwards.)
  const double res = s.tree.getResolution(), iso = 0.9;
  const double unobserved = std::numeric_limits<double>::quiet_NaN();
  auto index = [&](double v) { return static_cast<int>(std::floor(v / res)); };
  // Cubes of the voxel-centre lattice with an occupied corner: only they hold surface.
  std::unordered_set<std::uint64_t> cubes;
  std::vector<std::array<int, 3>> cube_origins;
  for (auto it = s.tree.begin_leafs(), end = s.tree.end_leafs(); it != end; ++it) {
    if (!s.tree.isNodeOccupied(*it)) continue;
    const double size = it.getSize();
    const int steps =
        std::max(1, static_cast<int>(std::lround(size / res)));  // pruned leaves cover several voxels
    const octomap::point3d c = it.getCoordinate();
    const int x0 = index(c.x() - size / 2 + res / 2), y0 = index(c.y() - size / 2 + res / 2),
              z0 = index(c.z() - size / 2 + res / 2);
    for (int a = 0; a < steps; ++a)
      for (int b = 0; b < steps; ++b)
        for (int d = 0; d < steps; ++d)
          for (int corner = 0; corner < 8; ++corner) {
            const int cx = x0 + a - (corner & 1), cy = y0 + b - ((corner >> 1) & 1),
                      cz = z0 + d - ((corner >> 2) & 1);
            if (cubes.insert(lattice_key(cx, cy, cz)).second) cube_origins.push_back({cx, cy, cz});
          }
  }
  std::unordered_map<std::uint64_t, double> values;
  auto value = [&](int x, int y, int z) {
    const std::uint64_t key = lattice_key(x, y, z);
    if (const auto found = values.find(key); found != values.end()) return found->second;
    const octomap::OcTreeNode* node = s.tree.search((x + 0.5) * res, (y + 0.5) * res, (z + 0.5) * res);
    const double v = node == nullptr ? unobserved : (s.tree.isNodeOccupied(node) ? 1.0 : -1.0);
    values.emplace(key, v);
    return v;
  };
  TriangleMesh mesh;
  auto crossing = [&](const Eigen::Vector3d& a, double va, const Eigen::Vector3d& b, double vb) {
    const double t = (iso - va) / (vb - va);
    return Eigen::Vector3d(s.T_WK * (a + t * (b - a)));
  };
  for (const auto& o : cube_origins) {
    std::array<Eigen::Vector3d, 8> p;
    std::array<double, 8> v;
    for (int corner = 0; corner < 8; ++corner) {
      const int x = o[0] + (corner & 1), y = o[1] + ((corner >> 1) & 1), z = o[2] + ((corner >> 2) & 1);
      p[static_cast<std::size_t>(corner)] =
          Eigen::Vector3d((x + 0.5) * res, (y + 0.5) * res, (z + 0.5) * res);
      v[static_cast<std::size_t>(corner)] = value(x, y, z);
    }
    for (const auto& tet : kTetrahedra) {
      // The surface separates observed free from observed occupied space: a tetrahedron
      // touching unobserved space (e.g. a trunk's inside) makes none.
      if (std::any_of(tet.begin(), tet.end(),
                      [&](int c) { return std::isnan(v[static_cast<std::size_t>(c)]); }))
        continue;
      std::array<int, 4> in{}, out{};
      int n_in = 0, n_out = 0;
      for (const int c : tet) (v[static_cast<std::size_t>(c)] > iso ? in[n_in++] : out[n_out++]) = c;
      auto edge = [&](int a, int b) {
        return crossing(p[static_cast<std::size_t>(a)], v[static_cast<std::size_t>(a)],
                        p[static_cast<std::size_t>(b)], v[static_cast<std::size_t>(b)]);
      };
      if (n_in == 1 || n_in == 3) {  // one vertex apart from the other three: one triangle
        const int lone = n_in == 1 ? in[0] : out[0];
        const auto& others = n_in == 1 ? out : in;
        for (int k = 0; k < 3; ++k) mesh.vertices.push_back(edge(lone, others[static_cast<std::size_t>(k)]));
      } else if (n_in == 2) {  // two and two: a quad, as two triangles
        const Eigen::Vector3d q0 = edge(in[0], out[0]), q1 = edge(in[0], out[1]), q2 = edge(in[1], out[1]),
                              q3 = edge(in[1], out[0]);
        mesh.vertices.insert(mesh.vertices.end(), {q0, q1, q2, q0, q2, q3});
      }
    }
  }
  return mesh;
}

}  // namespace canopy::submapper
