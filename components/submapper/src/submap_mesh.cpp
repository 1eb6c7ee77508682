// The submaps' surfaces as triangle meshes (marching tetrahedra over the voxel-centre
// lattice), and their PLY text.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include "canopy/lattice_key.hpp"
#include "submap.hpp"

namespace canopy::submapper {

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

namespace {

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
