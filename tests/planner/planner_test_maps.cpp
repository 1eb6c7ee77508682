#include "planner_test_maps.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "canopy/sim/stereo_camera.hpp"
#include "canopy/sim/world.hpp"
#include "canopy/submapper/submap_collection.hpp"

namespace canopy::planner::test {

void map_forest(const sim::Forest& forest, int submaps, SubmapSpace& space) {
  const sim::World world(forest);
  sim::StereoRig rig;
  rig.camera = {160, 120, 95, 95, 79.5, 59.5};
  submapper::SubmapperOptions options;
  options.keyframes_per_submap = 1;
  submapper::SubmapCollection map(options);
  std::vector<float> depth(160 * 120);
  std::vector<std::uint8_t> image(160 * 120);
  const int views = 48;
  for (int v = 0; v < views; ++v) {
    const int submap = v * submaps / views;
    if (static_cast<std::size_t>(submap) == map.size()) {
      // Each submap anchored at a different, rotated keyframe pose.
      Eigen::Isometry3d T_WK = Eigen::Isometry3d::Identity();
      T_WK.translation() = Eigen::Vector3d(2.0 * submap, -1.0 * submap, 1.5);
      T_WK.linear() = Eigen::AngleAxisd(0.4 * submap, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      map.add_keyframe(static_cast<std::uint64_t>(10 * submap), T_WK);
    }
    const double yaw = 2 * std::numbers::pi * v / 12.0;
    const double ring = 1.5 * (v % 4);
    Eigen::Isometry3d T_WS = Eigen::Isometry3d::Identity();
    T_WS.translation() =
        Eigen::Vector3d(ring * std::cos(yaw + 1), ring * std::sin(yaw + 1), 1.2 + 0.2 * (v % 3));
    T_WS.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    sim::render_view(world, rig.camera, T_WS * rig.T_SC1, {}, image.data(), depth.data(), 1);
    map.integrate({160, 120, 95, 95, 79.5, 59.5, depth.data()}, T_WS, rig.T_SC1);
  }
  for (std::size_t i = 0; i < map.size(); ++i)
    space.set_submap(map.id(i), map.anchor_state(i), map.version(i), map.T_WK(i), map.binary(i),
                     options.resolution_m);
}

double distance_to_axis(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double x, double y) {
  const Eigen::Vector2d p(x, y), a2 = a.head<2>(), d = b.head<2>() - a.head<2>();
  const double f = d.squaredNorm() > 0 ? std::clamp((p - a2).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
  return (a2 + f * d - p).norm();
}

}  // namespace canopy::planner::test
