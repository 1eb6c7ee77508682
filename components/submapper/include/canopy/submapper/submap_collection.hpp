// Keyframe-anchored occupancy submaps (the paper's Section III-E): each submap is an
// OctoMap octree in the frame K of its anchor keyframe, with T_WK following that
// keyframe's latest estimate. A depth frame taken at T_WS goes into the active
// submap through T_KC = T_WK⁻¹ · T_WS · T_SC; when SLAM re-estimates a keyframe,
// only its submap's T_WK changes (cost per update: the changed submaps only), and
// the map stays consistent without re-integrating anything. OctoMap stays inside
// the implementation (pimpl), out of this header.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "canopy/fields.hpp"

namespace canopy::submapper {

class FrameCarver;  // src/frame_carving.hpp

struct SubmapperOptions {
  double resolution_m = 0.1;
  double max_range_m = 6.5;       // the farthest depth integrated, whatever the image's own range
  int pixel_stride = 1;           // integrate every n-th pixel in both directions
  bool discretize = true;         // OctoMap's insertPointCloud(..., discretize): one ray per end voxel
  int keyframes_per_submap = 10;  // a new submap every n keyframes; the previous one is frozen
  bool IsValid(std::string* error) const;
  // All but max_range_m, whose parameter caps each depth frame's own range (0: no cap).
  template <class Visit>
  void visit_fields(Visit&& visit) {
    visit(field("resolution_m", resolution_m, "voxel size [m]", Bounds::range(0.01, 2)));
    visit(field("pixel_stride", pixel_stride, "integrate every n-th pixel", Bounds::range(1, 64)));
    visit(field("discretize", discretize, "one ray per end voxel (OctoMap's insertPointCloud discretize)"));
    visit(field("keyframes_per_submap", keyframes_per_submap, "a new submap every n keyframes",
                Bounds::range(1, 100000)));
  }
};

// A depth image as it comes from the depth component: metres along the optical axis
// of a pinhole camera (C: x right, y down, z forward); NaN or <= 0 means invalid;
// farther than the range (+Inf: nothing in range, REP 117) clears the ray up to the range:
// the nearer of the image's max_range_m and the collection's.
struct DepthImage {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  const float* depth = nullptr;  // row-major, width × height; NOT owned
  double max_range_m = 0;        // the range its depth covers (0: unknown, the collection's)
};

struct IntegrationReport {
  std::size_t points = 0;  // depth pixels integrated (valid; beyond the range: free rays)
  std::size_t submap = 0;  // index of the submap they went into
  double range_m = 0;      // the range integrated to: the image's or the collection's, the nearer
};

// A triangle soup (each triangle its own three vertices), in W.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;  // 3 per triangle
  std::size_t triangles() const { return vertices.size() / 3; }
};

// ASCII PLY of a triangle soup (merge submaps by appending their vertices).
std::string mesh_ply(const TriangleMesh& mesh);

struct AlignedBox {
  Eigen::Vector3d min, max;  // in W
};

// T_KC = T_WK⁻¹ · T_WS · T_SC.
Eigen::Isometry3d camera_in_submap(const Eigen::Isometry3d& T_WK, const Eigen::Isometry3d& T_WS,
                                   const Eigen::Isometry3d& T_SC);

class SubmapCollection {
 public:
  explicit SubmapCollection(const SubmapperOptions& options);
  ~SubmapCollection();
  SubmapCollection(const SubmapCollection&) = delete;
  SubmapCollection& operator=(const SubmapCollection&) = delete;

  // A new keyframe: every `keyframes_per_submap`-th one anchors a new active submap.
  // Returns the index of a submap it created, if any.
  std::optional<std::size_t> add_keyframe(std::uint64_t state_id, const Eigen::Isometry3d& T_WS);
  // Re-estimated states: submaps anchored to them move. Returns the indices moved.
  std::vector<std::size_t> update_poses(
      const std::vector<std::pair<std::uint64_t, Eigen::Isometry3d>>& changed);
  // Integrates a depth frame taken at T_WS (camera at T_SC on the body) into the active submap.
  // Throws std::logic_error when no keyframe has created a submap yet.
  IntegrationReport integrate(const DepthImage& image, const Eigen::Isometry3d& T_WS,
                              const Eigen::Isometry3d& T_SC);

  std::size_t size() const;
  std::uint64_t id(std::size_t submap) const;
  std::uint64_t anchor_state(std::size_t submap) const;
  const Eigen::Isometry3d& T_WK(std::size_t submap) const;
  std::uint32_t version(std::size_t submap) const;  // increases with every integration
  bool frozen(std::size_t submap) const;
  // Log-odds of the voxel at world point p (nullopt: never observed in this submap).
  std::optional<double> log_odds(std::size_t submap, const Eigen::Vector3d& p_W) const;
  // Observed and free: log-odds below `threshold` (OctoMap's free threshold is < 0).
  bool observed_free(std::size_t submap, const Eigen::Vector3d& p_W, double threshold = 0.0) const;
  bool occupied(std::size_t submap, const Eigen::Vector3d& p_W) const;
  std::optional<AlignedBox> bounds_W(std::size_t submap) const;
  // Centres of occupied voxels, in W.
  std::vector<Eigen::Vector3d> occupied_voxels_W(std::size_t submap) const;
  std::size_t memory_bytes(std::size_t submap) const;
  std::size_t memory_bytes() const;
  // OctoMap's binary stream (octomap_msgs' binary Octomap data).
  std::string binary(std::size_t submap) const;
  // The occupancy surface of a submap, through the centres of its occupied voxels,
  // by marching tetrahedra over the voxel-centre lattice (six tetrahedra per cube: the
  // marching-cubes idea without its 256-case table), where observed free space meets
  // observed occupied space (nothing is made next to unobserved space).
  // Placed with the submap's current T_WK, so it follows re-estimation.
  TriangleMesh mesh_W(std::size_t submap) const;

 private:
  struct Submap;
  SubmapperOptions options_;
  std::vector<std::unique_ptr<Submap>> submaps_;
  std::uint64_t keyframes_ = 0;
  std::unique_ptr<FrameCarver> carver_;  // its buffers, reused by every integration
};

}  // namespace canopy::submapper
