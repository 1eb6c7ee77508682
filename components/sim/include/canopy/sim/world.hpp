// Geometry queries against the forest: ray casting (for rendering and depth) and
// sphere collision (for the vehicle). Trunks are vertical cylinders on the plane
// z = 0, indexed in a uniform 2-D grid that rays walk cell by cell (Amanatides &
// Woo 1987), so a ray costs a few cells, not a test against every tree.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "canopy/sim/forest.hpp"

namespace canopy::sim {

enum class Surface : std::uint8_t { ground, trunk };

struct RayHit {
  double distance;        // along the (unit) ray [m]
  Eigen::Vector3d point;  // in W
  Surface surface;
  int tree = -1;  // index into Forest::trees for trunks
};

struct Contact {
  Surface surface;
  int tree = -1;
};

class World {
 public:
  explicit World(Forest forest, double cell_size_m = 2.0);

  const Forest& forest() const { return forest_; }
  // The first surface along origin + t·direction (direction of unit length), t in (0, max_range].
  std::optional<RayHit> cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                             double max_range) const;
  // The first surface a sphere of `radius` at `center` touches, if any.
  std::optional<Contact> sphere_contact(const Eigen::Vector3d& center, double radius) const;

 private:
  // A trunk as ray casting needs it, stored once per cell it overlaps, in cell order.
  struct Trunk {
    double x, y, radius_sq, height;
    int tree;
  };
  std::size_t cell_index(int cx, int cy) const { return static_cast<std::size_t>(cy) * n_ + cx; }

  Forest forest_;
  double cell_size_;
  double origin_;  // world coordinate of the grid's low edge (both axes)
  int n_;
  double tallest_ = 0;
  std::vector<std::size_t> cell_begin_;  // trunks of cell i: [cell_begin_[i], cell_begin_[i + 1])
  std::vector<Trunk> trunks_;
};

}  // namespace canopy::sim
