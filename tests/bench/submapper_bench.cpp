// Submapper benchmarks (JSON lines):
//   integration: one 640×480 simulator depth frame into a 0.1 m submap, 6.5 m range,
//                discretize on, at pixel strides 1, 2, 4 (median and p95 over frames
//                along a straight flight through the default forest);
//   submap_pose_update: moving one of 500 submaps after a re-estimation;
//   map_memory: a 500 m lawnmower through the default forest (320×240 depth every metre,
//               a keyframe per metre, a submap per 10 keyframes) in submaps vs the same
//               frames in one monolithic octree, at 0.1 m.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "bench_statistics.hpp"
#include "canopy/sim/forest.hpp"
#include "canopy/sim/stereo_camera.hpp"
#include "canopy/submapper/submap_collection.hpp"

namespace {

using canopy::bench::percentile;

Eigen::Isometry3d pose(double x, double y) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, 1.5);
  return T;
}

}  // namespace

int main() {
  using clock = std::chrono::steady_clock;
  const canopy::sim::World world(canopy::sim::generate_forest({}));
  const canopy::sim::StereoRig rig;
  const auto& cam = rig.camera;
  // Depth frames along 10 m of flight, rendered once.
  std::vector<std::vector<float>> frames;
  std::vector<std::uint8_t> image(static_cast<std::size_t>(cam.width) * cam.height);
  for (int i = 0; i < 12; ++i) {
    frames.emplace_back(image.size());
    canopy::sim::render_view(world, cam, pose(0.8 * i, 0) * rig.T_SC1, {}, image.data(), frames.back().data(),
                             1);
  }
  for (const int stride : {1, 2, 4}) {
    canopy::submapper::SubmapperOptions options;
    options.pixel_stride = stride;
    canopy::submapper::SubmapCollection map(options);
    map.add_keyframe(0, pose(0, 0));
    std::vector<double> ms;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const auto start = clock::now();
      map.integrate({cam.width, cam.height, cam.fx, cam.fy, cam.cx, cam.cy, frames[i].data()},
                    pose(0.8 * i, 0), rig.T_SC1);
      ms.push_back(std::chrono::duration<double, std::milli>(clock::now() - start).count());
    }
    std::printf(
        "{\"bench\":\"integration\",\"stride\":%d,\"resolution_m\":0.1,\"max_range_m\":6.5,\"frames\":%zu,"
        "\"p50_ms\":%.2f,\"p95_ms\":%.2f,\"submap_bytes\":%zu}\n",
        stride, ms.size(), percentile(ms, 0.5), percentile(ms, 0.95), map.memory_bytes());
  }
  canopy::submapper::SubmapperOptions options;
  options.keyframes_per_submap = 1;
  canopy::submapper::SubmapCollection map(options);
  for (std::uint64_t k = 0; k < 500; ++k) map.add_keyframe(k, pose(static_cast<double>(k), 0));
  std::vector<double> us;
  for (int i = 0; i < 2000; ++i) {
    const std::uint64_t k = static_cast<std::uint64_t>(i * 7919) % 500;
    const auto start = clock::now();
    map.update_poses({{k, pose(static_cast<double>(k) + 0.01 * (i % 3), 0.02)}});
    us.push_back(std::chrono::duration<double, std::micro>(clock::now() - start).count());
  }
  std::printf("{\"bench\":\"submap_pose_update\",\"submaps\":500,\"p50_us\":%.3f,\"p99_us\":%.3f}\n",
              percentile(us, 0.5), percentile(us, 0.99));

  // Lawnmower legs along x at y = -20, -16, …, 100 m each, facing the direction of travel.
  const canopy::sim::PinholeCamera small{320, 240, 190, 190, 159.5, 119.5};
  canopy::submapper::SubmapCollection submaps(canopy::submapper::SubmapperOptions{});
  canopy::submapper::SubmapperOptions one_map;
  one_map.keyframes_per_submap = 1'000'000;
  canopy::submapper::SubmapCollection monolithic(one_map);
  monolithic.add_keyframe(0, Eigen::Isometry3d::Identity());
  std::vector<float> depth(static_cast<std::size_t>(small.width) * small.height);
  std::vector<std::uint8_t> pixels(depth.size());
  double distance = 0;
  for (std::uint64_t step = 0; distance < 500.0; ++step, distance += 1.0) {
    const int leg = static_cast<int>(step / 100);
    const double along = static_cast<double>(step % 100) - 50.0;
    const bool east = leg % 2 == 0;
    Eigen::Isometry3d T_WS = Eigen::Isometry3d::Identity();
    T_WS.linear() = Eigen::AngleAxisd(east ? 0.0 : M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T_WS.translation() = Eigen::Vector3d(east ? along : -along, -20.0 + 4.0 * leg, 1.5);
    canopy::sim::render_view(world, small, T_WS * rig.T_SC1, {}, pixels.data(), depth.data(), 1);
    const canopy::submapper::DepthImage image{small.width, small.height, small.fx,    small.fy,
                                              small.cx,    small.cy,     depth.data()};
    submaps.add_keyframe(step, T_WS);
    submaps.integrate(image, T_WS, rig.T_SC1);
    monolithic.integrate(image, T_WS, rig.T_SC1);
  }
  std::printf(
      "{\"bench\":\"map_memory\",\"distance_m\":%.0f,\"resolution_m\":0.1,\"submaps\":%zu,\"submaps_bytes\":%"
      "zu,"
      "\"monolithic_bytes\":%zu,\"depth_width\":%d,\"depth_height\":%d}\n",
      distance, submaps.size(), submaps.memory_bytes(), monolithic.memory_bytes(), small.width, small.height);
  return 0;
}
