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
    params: {duration_s: 4, rig: )" CANOPY_SMALL_RIG R"(}
    inputs: {command: /control/command}
    outputs: {stereo: /cam/stereo, truth: /sim/truth, depth: /sim/depth, tf_static: /tf_static}
  pilot: {type: test.attitude_pattern, params: {pitch_deg: 8}, outputs: {out: /control/command}}
  depth: {type: depth.truth, params: {max_depth_m: 6.5}, inputs: {truth: /sim/depth}, outputs: {depth: /depth}}
  estimator:
    type: estimator.drift
    params: {keyframe_distance_m: 0.5)") +
         (per_frame_states
              ? "}\n    inputs: {truth: /sim/truth, frames: /cam/stereo, tf_static: /tf_static}\n"
              : ", update_rate_hz: 1}\n    inputs: {truth: /sim/truth}\n") +
         R"(    outputs: {update: /estimator/update}
  submapper:
    type: submapper.octomap
    params: {keyframes_per_submap: 2, publish_rate_hz: 5}
    inputs: {depth: /depth, update: /estimator/update, tf_static: /tf_static}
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

// Depth with no mount for its camera: the submapper says what it waits for, then fails
// naming the transform and the topic it listened on.
TEST(Submapper, DepthWithoutItsCamerasMountIsAnErrorNamingTheTopic) {
  test::TempDir dir;
  std::string yaml = graph(true);
  const std::string submapper_mounts =
      "update: /estimator/update, tf_static: /tf_static}\n    outputs: {submaps";
  yaml.replace(yaml.find(submapper_mounts), submapper_mounts.size(),
               "update: /estimator/update, tf_static: /rig/nobody}\n    outputs: {submaps");
  const auto r =
      test::run_canopy({"run", dir.write("map.yaml", yaml), "--set", "submapper.mount_timeout_s=1"});
  EXPECT_NE(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("waiting for the mount of C1 in S on /rig/nobody"));
  EXPECT_THAT(r.err, HasSubstr("no transform S → C1 on topic '/rig/nobody' after waiting 1000 ms"));
}

}  // namespace
}  // namespace canopy
