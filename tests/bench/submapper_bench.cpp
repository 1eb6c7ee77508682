// Submapper benchmarks (JSON lines):
//   integration: one 640×480 simulator depth frame into a 0.1 m submap, 6.5 m range,
//                discretize on, at pixel strides 1, 2, 4 (median and p95 over frames
//                along a straight flight through the default forest);
//   submap_pose_update: moving one of 500 submaps after a re-estimation.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "canopy/sim/forest.hpp"
#include "canopy/sim/stereo_camera.hpp"
#include "canopy/submapper/submap_collection.hpp"

namespace {

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::lround(q * static_cast<double>(v.size() - 1)))];
}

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
  return 0;
}
