#include "canopy/eval/mesh.hpp"

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace canopy::eval {

namespace {

pcl::PointCloud<pcl::PointXYZ>::Ptr cloud_of(const std::vector<Eigen::Vector3d>& points) {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->reserve(points.size());
  for (const auto& p : points)
    cloud->push_back(
        pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())));
  return cloud;
}

// Squared distance from each query to its nearest point of `cloud`.
std::vector<float> nearest_sq(const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud,
                              const std::vector<Eigen::Vector3d>& queries) {
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(cloud);
  std::vector<int> index(1);
  std::vector<float> distance(1);
  std::vector<float> out;
  out.reserve(queries.size());
  for (const auto& q : queries) {
    const pcl::PointXYZ p(static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z()));
    tree.nearestKSearch(p, 1, index, distance);
    out.push_back(distance[0]);
  }
  return out;
}

}  // namespace

Mesh read_ply(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot read mesh '" + path + "'");
  std::string line;
  std::getline(in, line);
  if (line.rfind("ply", 0) != 0) throw std::invalid_argument(path + ": not a PLY file");
  std::size_t vertices = 0, faces = 0, line_number = 1;
  bool ascii = false;
  while (std::getline(in, line)) {
    ++line_number;
    std::istringstream words(line);
    std::string word, kind;
    words >> word;
    if (word == "format") {
      words >> kind;
      ascii = kind == "ascii";
    } else if (word == "element") {
      words >> kind;
      if (kind == "vertex") words >> vertices;
      if (kind == "face") words >> faces;
    } else if (word == "end_header") {
      break;
    }
  }
  if (!ascii) throw std::invalid_argument(path + ": only ASCII PLY is read");
  Mesh mesh;
  for (std::size_t i = 0; i < vertices; ++i) {
    ++line_number;
    if (!std::getline(in, line))
      throw std::invalid_argument(path + ": ends before vertex " + std::to_string(i));
    std::istringstream v(line);
    Eigen::Vector3d p;
    if (!(v >> p.x() >> p.y() >> p.z()))
      throw std::invalid_argument(path + ":" + std::to_string(line_number) + ": a vertex needs x y z");
    mesh.vertices.push_back(p);
  }
  for (std::size_t i = 0; i < faces; ++i) {
    ++line_number;
    if (!std::getline(in, line))
      throw std::invalid_argument(path + ": ends before face " + std::to_string(i));
    std::istringstream f(line);
    int count = 0;
    std::array<int, 3> t{};
    if (!(f >> count >> t[0] >> t[1] >> t[2]) || count != 3)
      throw std::invalid_argument(path + ":" + std::to_string(line_number) + ": only triangles are read");
    for (const int index : t)
      if (index < 0 || static_cast<std::size_t>(index) >= vertices)
        throw std::invalid_argument(path + ":" + std::to_string(line_number) + ": vertex index out of range");
    mesh.triangles.push_back(t);
  }
  return mesh;
}

std::vector<Eigen::Vector3d> sample_surface(const Mesh& mesh, double spacing, const Box& region) {
  std::vector<Eigen::Vector3d> samples = distinct_vertices(mesh, region);
  auto keep = [&](const Eigen::Vector3d& p) {
    if (region.contains(p)) samples.push_back(p);
  };
  for (const auto& t : mesh.triangles) {
    // Rows parallel to the longest edge, `spacing` apart, each sampled every `spacing`:
    // as many samples as the area needs, also for long thin triangles (trunk sides).
    std::array<Eigen::Vector3d, 3> p{mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]};
    int longest = 0;
    for (int e = 1; e < 3; ++e)
      if ((p[(e + 1) % 3] - p[e]).norm() > (p[(longest + 1) % 3] - p[longest]).norm()) longest = e;
    const Eigen::Vector3d a = p[longest], b = p[(longest + 1) % 3], apex = p[(longest + 2) % 3];
    const double base = (b - a).norm();
    if (!(base > 0)) continue;
    const double height = (b - a).cross(apex - a).norm() / base;
    const int rows = std::max(1, static_cast<int>(std::ceil(height / spacing)));
    for (int r = 0; r <= rows; ++r) {
      const double f = static_cast<double>(r) / rows;
      const Eigen::Vector3d from = a + f * (apex - a), to = b + f * (apex - b);
      const int steps = std::max(1, static_cast<int>(std::ceil((1 - f) * base / spacing)));
      for (int k = 0; k <= steps; ++k) keep(from + (to - from) * (static_cast<double>(k) / steps));
    }
  }
  return samples;
}

std::vector<Eigen::Vector3d> distinct_vertices(const Mesh& mesh, const Box& region) {
  std::vector<Eigen::Vector3d> points;
  for (const auto& v : mesh.vertices)
    if (region.contains(v)) points.push_back(v);
  auto lexicographic = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::tie(a.x(), a.y(), a.z()) < std::tie(b.x(), b.y(), b.z());
  };
  std::sort(points.begin(), points.end(), lexicographic);
  points.erase(std::unique(points.begin(), points.end()), points.end());
  return points;
}

MeshQuality mesh_quality(const Mesh& reference, const Mesh& reconstruction, double reference_spacing,
                         const Box& region) {
  const std::vector<Eigen::Vector3d> surface = sample_surface(reference, reference_spacing, region);
  const std::vector<Eigen::Vector3d> points = distinct_vertices(reconstruction, region);
  if (surface.empty() || points.empty())
    throw std::invalid_argument(
        "mesh_quality: the reference and the reconstruction need vertices in the region");
  MeshQuality q;
  q.reference_samples = surface.size();
  q.reconstruction_points = points.size();
  double sum_sq = 0;
  for (const float d : nearest_sq(cloud_of(surface), points)) sum_sq += d;
  q.accuracy_rmse_m = std::sqrt(sum_sq / static_cast<double>(points.size()));
  std::size_t within_02 = 0, within_05 = 0;
  for (const float d : nearest_sq(cloud_of(points), surface)) {
    within_02 += d <= 0.2F * 0.2F;
    within_05 += d <= 0.5F * 0.5F;
  }
  q.completeness_0_2 = static_cast<double>(within_02) / surface.size();
  q.completeness_0_5 = static_cast<double>(within_05) / surface.size();
  return q;
}

}  // namespace canopy::eval
