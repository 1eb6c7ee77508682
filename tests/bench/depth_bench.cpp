// Depth benchmark (JSON lines): depth.sgbm's matcher on 640×480 simulator frames of
// the forest, ms per frame (p50 over frames) with 1 and 2 OpenCV threads, for SGBM
// modes and disparity ranges, with the mean absolute depth error and the density
// against the rendered ground truth below 6.5 m in the same run. References: the
// paper's CNN 217 ms (Jetson GPU) and 0.63 m; goal ≤ 35 ms and ≤ 0.3 m.
#include <opencv2/core/utility.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "bench_statistics.hpp"
#include "canopy/depth/stereo_matcher.hpp"
#include "canopy/sim/forest.hpp"
#include "canopy/sim/stereo_camera.hpp"
#include "canopy/sim/world.hpp"

int main() {
  const canopy::sim::World world(canopy::sim::generate_forest({}));
  const canopy::sim::StereoRig rig;
  const int w = rig.camera.width, h = rig.camera.height;
  std::vector<canopy::sim::StereoImages> frames;
  for (int i = 0; i < 12; ++i) {
    Eigen::Isometry3d T_WS = Eigen::Isometry3d::Identity();
    T_WS.translation() = Eigen::Vector3d(1.5 * i, 0.3 * i, 1.5);
    T_WS.linear() = Eigen::AngleAxisd(0.5 * i, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    frames.push_back(canopy::sim::render_stereo(world, rig, T_WS, {}, i));
  }
  struct Case {
    std::string mode;
    int disparities;
    bool wls;
    double downscale = 1.0;
  };
  for (const Case& c : {Case{"3way", 64, false}, Case{"3way", 128, false}, Case{"sgbm", 64, false},
                        Case{"hh4", 64, false}, Case{"3way", 64, true}, Case{"3way", 32, false, 0.5}}) {
    for (const int threads : {1, 2}) {
      cv::setNumThreads(threads);
      canopy::depth::SgbmOptions options;
      options.mode = c.mode;
      options.num_disparities = c.disparities;
      options.wls = c.wls;
      options.downscale = c.downscale;
      canopy::depth::StereoMatcher matcher(options);
      std::vector<double> ms;
      double abs_sum = 0;
      std::size_t valid = 0, in_range = 0;
      for (const auto& f : frames) {
        const auto start = std::chrono::steady_clock::now();
        const auto disparity = matcher.disparity({w, h, 1, static_cast<std::size_t>(w), f.left.data()},
                                                 {w, h, 1, static_cast<std::size_t>(w), f.right.data()});
        const auto depth = canopy::depth::depth_from_disparity(disparity, rig.camera.fx, rig.baseline_m, 6.5);
        ms.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
        for (std::size_t i = 0; i < depth.size(); ++i) {
          if (!(f.depth[i] < 6.5)) continue;
          ++in_range;
          if (!std::isfinite(depth[i])) continue;
          ++valid;
          abs_sum += std::abs(depth[i] - f.depth[i]);
        }
      }
      std::printf(
          "{\"bench\":\"depth\",\"component\":\"depth.sgbm\",\"mode\":\"%s\",\"num_disparities\":%d,\"wls\":%"
          "s,"
          "\"downscale\":%.2f,\"threads\":%d,\"width\":%d,\"height\":%d,\"frames\":%zu,\"p50_ms\":%.1f,\"mae_"
          "m\":%.3f,\"density\":%.3f}\n",
          c.mode.c_str(), c.disparities, c.wls ? "true" : "false", c.downscale, threads, w, h, frames.size(),
          canopy::bench::percentile(ms, 0.5), valid > 0 ? abs_sum / valid : 0.0,
          in_range > 0 ? static_cast<double>(valid) / in_range : 0.0);
    }
  }
}
