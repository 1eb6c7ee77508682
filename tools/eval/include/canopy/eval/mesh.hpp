// Reconstruction quality as the paper measures it (Section IV, Table II): accuracy is
// the RMSE of the reconstruction's vertices to the reference surface, completeness the
// fraction of the reference surface (sampled densely) with a reconstructed point
// within 0.2 m and 0.5 m. Nearest neighbours by a PCL k-d tree, inside the
// implementation only.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

namespace canopy::eval {

struct Mesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
};

// ASCII PLY with x, y, z vertex properties first and triangle faces; throws
// std::invalid_argument naming the file and what is wrong.
Mesh read_ply(const std::string& path);

// An axis-aligned region of W: evaluation can be limited to where the vehicle could see.
struct Box {
  Eigen::Vector3d min = Eigen::Vector3d::Constant(-1e300), max = Eigen::Vector3d::Constant(1e300);
  bool contains(const Eigen::Vector3d& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
};

// Points on every triangle, no two neighbours farther apart than `spacing` (and the
// vertices), keeping those inside `region`.
std::vector<Eigen::Vector3d> sample_surface(const Mesh& mesh, double spacing, const Box& region = {});

// The distinct vertices inside `region` (a mesh exported as separate faces repeats each
// corner up to 24 times).
std::vector<Eigen::Vector3d> distinct_vertices(const Mesh& mesh, const Box& region = {});

struct MeshQuality {
  double accuracy_rmse_m = 0;   // reconstruction vertices → reference surface samples
  double completeness_0_2 = 0;  // reference samples with a reconstruction point within 0.2 m
  double completeness_0_5 = 0;  // … within 0.5 m
  std::size_t reference_samples = 0, reconstruction_points = 0;  // inside the region
};

// `reference_spacing`: sampling of the reference surface (the accuracy is resolved to
// about spacing/2; a 128 m ground square at 0.05 m is 6.6 M samples). Both meshes are
// evaluated inside `region` only, and the reconstruction's points are its distinct
// vertices. Throws std::invalid_argument when either has nothing in the region.
MeshQuality mesh_quality(const Mesh& reference, const Mesh& reconstruction, double reference_spacing = 0.05,
                         const Box& region = {});

}  // namespace canopy::eval
