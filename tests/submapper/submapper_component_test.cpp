// submapper.octomap in a graph: depth frames matched to estimator states by exact
// stamp, submaps created as keyframes come, frames without a state dropped and counted.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace canopy {
namespace {

using ::testing::ContainsRegex;
using ::testing::HasSubstr;

std::string graph(bool per_frame_states) {
  return std::string(R"(clock: sim
executor: lockstep
realtime_factor: 0
stop_timeout_s: 30    # the mesh is written at stop
dds: {export: [/map/cloud, /map/status]}    # subscribers (the DDS bridge), on this test's own domain
components:
  sim:
    type: sim.forest
    owns_clock: true
    params: {duration_s: 4, camera.width: 160, camera.height: 120, camera.focal_px: 95}
    inputs: {command: /control/command}
    outputs: {stereo: /cam/stereo, truth: /sim/truth, depth: /sim/depth}
  pilot: {type: test.attitude_pattern, params: {pitch_deg: 8}, outputs: {out: /control/command}}
  depth: {type: depth.truth, params: {max_depth_m: 6.5}, inputs: {truth: /sim/depth}, outputs: {depth: /depth}}
  estimator:
    type: estimator.drift
    params: {keyframe_distance_m: 0.5)") +
         (per_frame_states ? "}\n    inputs: {truth: /sim/truth, frames: /cam/stereo}\n"
                           : ", update_rate_hz: 1}\n    inputs: {truth: /sim/truth}\n") +
         R"(    outputs: {update: /estimator/update}
  submapper:
    type: submapper.octomap
    params: {camera.focal_px: 95, keyframes_per_submap: 2, publish_rate_hz: 5}
    inputs: {depth: /depth, update: /estimator/update}
    outputs: {submaps: /map/submaps, poses: /map/submap_poses, cloud: /map/cloud, status: /map/status}
)";
}

TEST(Submapper, IntegratesEveryFrameWithItsState) {
  test::TempDir dir;
  const std::string mesh = (dir.path() / "map.ply").string();
  const auto r =
      test::run_canopy({"run", dir.write("map.yaml", graph(true)), "--set", "submapper.export_mesh=" + mesh});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err,
              ContainsRegex("submapper: [2-9][0-9]* submaps, [0-9]+ bytes; 60 frames integrated, 0 dropped"));
  EXPECT_THAT(r.err, ContainsRegex("/map/submaps +[1-9]"));
  EXPECT_THAT(r.err, ContainsRegex("/map/submap_poses +[1-9]"));
  EXPECT_THAT(r.err, ContainsRegex("wrote [1-9][0-9]* triangles to "));
  EXPECT_THAT(r.err, ContainsRegex("dds out /map/cloud: [1-9][0-9]* sent"));
  EXPECT_THAT(r.err, ContainsRegex("/map/status +[1-9][0-9]* "));
  EXPECT_TRUE(dir.read("map.ply").starts_with("ply\nformat ascii 1.0\n"));
}

TEST(Submapper, FramesWithoutAStateAreDroppedAndCounted) {
  test::TempDir dir;
  const auto r = test::run_canopy({"run", dir.write("map.yaml", graph(false))});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("no estimator state with its stamp"));
  EXPECT_THAT(r.err, ContainsRegex("frames integrated, [1-9][0-9]* dropped without a state"));
}

}  // namespace
}  // namespace canopy
