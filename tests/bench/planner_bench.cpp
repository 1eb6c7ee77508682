// Planner benchmarks (JSON lines):
//   free_space_grid: building one submap's grid (DESIGN's map: 40 m × 40 m × 4 m at
//                    0.1 m, trunks of the default forest), ms and voxels;
//   free_space_grid_submap: the grid of a submap as the mission sends it (the real
//                    submapper's OctoMap stream after 15 m of flight), p50 ms;
//   segment_check:   one 5 m segment checked in that map, µs (p50, p99);
//   planning:        per planner, the same 20 seeded start–goal pairs (≥ 20 m apart)
//                    in that map, 0.5 s each: success rate, time to the first solution
//                    and path length over the straight line (medians), and the mean
//                    time per attempt (planners stop early at a path within
//                    near_straight_fraction of the straight line; Informed RRT* also
//                    without).
#include <chrono>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "bench_statistics.hpp"
#include "canopy/planner/path_planner.hpp"
#include "canopy/planner/submap_space.hpp"
#include "canopy/sim/forest.hpp"
#include "canopy/sim/stereo_camera.hpp"
#include "canopy/sim/world.hpp"
#include "canopy/submapper/submap_collection.hpp"

namespace {

using canopy::bench::percentile;
using Eigen::Vector3d;
using clock_type = std::chrono::steady_clock;

double ms_since(clock_type::time_point t) {
  return std::chrono::duration<double, std::milli>(clock_type::now() - t).count();
}

// All observed: free except inside trunks and below the ground.
canopy::planner::FreeSpaceGrid::DenseVoxels forest_voxels(const canopy::sim::Forest& forest, double half) {
  canopy::planner::FreeSpaceGrid::DenseVoxels d;
  d.resolution_m = 0.1;
  const int n = static_cast<int>(2 * half / d.resolution_m);
  d.origin_cell = {-n / 2, -n / 2, -1};
  d.size = {n, n, 41};
  d.voxels.assign(static_cast<std::size_t>(n) * n * 41, canopy::planner::FreeSpaceGrid::Voxel::free);
  for (const auto& t : forest.trees) {
    if (std::abs(t.x) > half + 1 || std::abs(t.y) > half + 1) continue;
    for (int y = 0; y < n; ++y) {
      for (int x = 0; x < n; ++x) {
        const double cx = (x - n / 2 + 0.5) * 0.1, cy = (y - n / 2 + 0.5) * 0.1;
        if (std::hypot(cx - t.x, cy - t.y) > t.radius) continue;
        for (int z = 0; z < 41; ++z)
          d.voxels[(static_cast<std::size_t>(z) * n + y) * n + x] =
              canopy::planner::FreeSpaceGrid::Voxel::occupied;
      }
    }
  }
  for (std::size_t i = 0; i < static_cast<std::size_t>(n) * n; ++i)
    d.voxels[i] = canopy::planner::FreeSpaceGrid::Voxel::occupied;  // the ground layer
  return d;
}

void run(double trees_per_hectare) {
  canopy::sim::ForestOptions fo;
  fo.clear_radius_m = 0;
  fo.trees_per_hectare = trees_per_hectare;
  fo.min_spacing_m = 1.5;
  const canopy::sim::Forest forest = canopy::sim::generate_forest(fo);
  const double half = 20;
  int trunks = 0;
  for (const auto& t : forest.trees) trunks += std::abs(t.x) < half && std::abs(t.y) < half;
  const auto voxels = forest_voxels(forest, half);
  canopy::planner::SubmapSpace space({});
  const auto built = clock_type::now();
  space.set_submap(0, 0, 1, Eigen::Isometry3d::Identity(), voxels);
  std::printf(
      "{\"bench\":\"free_space_grid\",\"trees_per_hectare\":%.0f,\"voxels\":%zu,\"trunks\":%d,\"ms\":%.1f,"
      "\"bytes\":%zu}\n",
      trees_per_hectare, voxels.voxels.size(), trunks, ms_since(built), space.memory_bytes());

  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> xy(-half + 1, half - 1), z(1.0, 2.5);
  auto free_point = [&] {
    while (true) {
      const Vector3d p(xy(rng), xy(rng), z(rng));
      if (space.point_valid(p)) return p;
    }
  };
  std::vector<double> us;
  int valid_segments = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vector3d a = free_point();
    const Vector3d d = Vector3d(xy(rng), xy(rng), 0).normalized();
    const auto t = clock_type::now();
    const bool valid = space.segment_valid(a, a + 5 * d);
    us.push_back(ms_since(t) * 1e3);
    valid_segments += valid;
  }
  std::printf(
      "{\"bench\":\"segment_check\",\"trees_per_hectare\":%.0f,\"length_m\":5,\"step_m\":%.3f,\"p50_us\":%."
      "2f,"
      "\"p99_us\":%.2f,\"valid_fraction\":%.3f}\n",
      trees_per_hectare, space.options().check_step_m, percentile(us, 0.5), percentile(us, 0.99),
      valid_segments / static_cast<double>(us.size()));

  std::vector<std::pair<Vector3d, Vector3d>> queries;
  while (queries.size() < 20) {
    const Vector3d a = free_point(), b = free_point();
    if ((a - b).norm() >= 20) queries.emplace_back(a, b);
  }
  canopy::planner::seed_planning(1);
  // Informed RRT* also without stopping at a near-straight path, to its time limit.
  const std::vector<std::pair<std::string, double>> planners{
      {"InformedRRTstar", canopy::planner::PathPlannerOptions{}.near_straight_fraction},
      {"InformedRRTstar", 0.0},
      {"RRTConnect", canopy::planner::PathPlannerOptions{}.near_straight_fraction},
      {"BITstar", canopy::planner::PathPlannerOptions{}.near_straight_fraction}};
  for (const auto& [planner, near_straight] : planners) {
    canopy::planner::PathPlannerOptions o;
    o.planner = planner;
    o.near_straight_fraction = near_straight;
    o.time_limit_s = 0.5;
    o.altitude_min_m = 0.8;
    o.altitude_max_m = 2.7;
    std::vector<double> first_ms, ratio;
    double total_ms = 0;  // every attempt, solved or not
    int solved = 0;
    for (const auto& [a, b] : queries) {
      const auto result = canopy::planner::plan_path(space, a, b, o);
      total_ms += result.total_ms;
      if (!result.ok()) continue;
      ++solved;
      first_ms.push_back(result.first_solution_ms);
      ratio.push_back(result.length_m / (b - a).norm());
    }
    std::printf(
        "{\"bench\":\"planning\",\"planner\":\"%s\",\"trees_per_hectare\":%.0f,\"trunks\":%d,\"queries\":%zu,"
        "\"time_limit_s\":0.5,\"success_rate\":%.3f,\"first_solution_ms\":%.2f,\"length_ratio\":%.4f,"
        "\"near_straight_fraction\":%.2f,\"attempt_ms_mean\":%.2f}\n",
        planner.c_str(), trees_per_hectare, trunks, queries.size(),
        static_cast<double>(solved) / queries.size(), percentile(first_ms, 0.5), percentile(ratio, 0.5),
        near_straight, total_ms / static_cast<double>(queries.size()));
  }
}

// The mission's camera (320×240, f = 190 px, depth at 5 Hz) flying 15 m straight at
// 1.5 m/s and 1.5 m height through the forest, integrated by the real submapper into one
// submap; its OctoMap stream read into a grid, as the planner does for every snapshot.
void submap_grid(double trees_per_hectare) {
  canopy::sim::ForestOptions fo;
  fo.trees_per_hectare = trees_per_hectare;
  const canopy::sim::World world(canopy::sim::generate_forest(fo));
  const canopy::sim::PinholeCamera camera{320, 240, 190, 190, 159.5, 119.5};
  canopy::submapper::SubmapperOptions options;
  canopy::submapper::SubmapCollection map(options);
  map.add_keyframe(0, Eigen::Isometry3d::Identity());
  std::vector<float> depth(320 * 240);
  std::vector<std::uint8_t> image(320 * 240);
  const Eigen::Isometry3d T_SC = canopy::sim::StereoRig{}.T_SC1;  // looking forward
  const int frames = 50;
  for (int f = 0; f < frames; ++f) {
    Eigen::Isometry3d T_WS = Eigen::Isometry3d::Identity();
    T_WS.translation() = Vector3d(-7.5 + 0.3 * f, 0.0, 1.5);
    canopy::sim::render_view(world, camera, T_WS * T_SC, {}, image.data(), depth.data(), 1);
    map.integrate({320, 240, 190, 190, 159.5, 119.5, depth.data()}, T_WS, T_SC);
  }
  const std::string binary = map.binary(0);
  std::vector<double> ms;
  std::size_t safe = 0;
  for (int k = 0; k < 15; ++k) {
    const auto t = clock_type::now();
    const auto grid = canopy::planner::FreeSpaceGrid::from_octomap_binary(binary, options.resolution_m, 0.35);
    ms.push_back(ms_since(t));
    safe = grid.safe_voxels();
  }
  std::printf(
      "{\"bench\":\"free_space_grid_submap\",\"trees_per_hectare\":%.0f,\"frames\":%d,\"stream_bytes\":%zu,"
      "\"safe_voxels\":%zu,\"ms\":%.2f,\"p90_ms\":%.2f}\n",
      trees_per_hectare, frames, binary.size(), safe, percentile(ms, 0.5), percentile(ms, 0.9));
}

}  // namespace

// The paper's forest (378 trees/ha) and DESIGN.md's planning budget map (200 trunks
// in 40 m × 40 m: 1250 trees/ha).
int main() {
  run(378);
  run(1250);
  submap_grid(378);
}
