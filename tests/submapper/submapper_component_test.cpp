// submapper.octomap in a graph: depth frames matched to estimator states by exact
// stamp, submaps created as keyframes come, frames without a state dropped and counted.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace canopy {
namespace {

using ::testing::ContainsRegex;
using ::testing::HasSubstr;

// The fixture's simulated forest and true depth, flown by a pitch pattern, mapped with
// estimator.drift's keyframes every 0.5 m: with a state at every frame's stamp, or only
// at 1 Hz. `mounts` is the topic the submapper takes the camera's mount from.
std::string graph(bool per_frame_states, const std::string& mounts = "/tf_static") {
  return std::string(test::kLockstepSettings) + "stop_timeout_s: 30    # the mesh is written at stop\n" +
         "dds: {export: [/map/cloud, /map/status]}    # subscribers (the DDS bridge), on this test's own "
         "domain\n" +
         "include: [{file: " + test::graph_fixture("forest_mapping.yaml") +
         ", except: [estimator, submapper]}]\n" +
         R"(components:
  pilot: {type: test.attitude_pattern, params: {pitch_deg: 8}, outputs: {out: /control/command}}
  estimator:
    type: estimator.drift
    params: {keyframe_distance_m: 0.5)" +
         (per_frame_states
              ? "}\n    inputs: {truth: /sim/truth, frames: /cam/stereo, tf_static: /tf_static}\n"
              : ", update_rate_hz: 1}\n    inputs: {truth: /sim/truth}\n") +
         R"(    outputs: {update: /estimator/update}
  submapper:
    type: submapper.octomap
    params: {keyframes_per_submap: 2, publish_rate_hz: 5}
    inputs: {depth: /depth, update: /estimator/update, tf_static: )" +
         mounts + R"(}
    outputs: {submaps: /map/submaps, poses: /map/submap_poses, cloud: /map/cloud, status: /map/status}
)";
}

constexpr const char* kFourSeconds = "sim.duration_s=4";

TEST(Submapper, IntegratesEveryFrameWithItsState) {
  test::TempDir dir;
  const std::string mesh = (dir.path() / "map.ply").string();
  const auto r = test::run_canopy({"run", dir.write("map.yaml", graph(true)), "--set", kFourSeconds, "--set",
                                   "submapper.export_mesh=" + mesh});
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
  const auto r = test::run_canopy({"run", dir.write("map.yaml", graph(false)), "--set", kFourSeconds});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("no estimator state with its stamp"));
  EXPECT_THAT(r.err, ContainsRegex("frames integrated, [1-9][0-9]* dropped without a state"));
}

// Depth with no mount for its camera: the submapper says what it waits for, then fails
// naming the transform and the topic it listened on.
TEST(Submapper, DepthWithoutItsCamerasMountIsAnErrorNamingTheTopic) {
  test::TempDir dir;
  const auto r = test::run_canopy({"run", dir.write("map.yaml", graph(true, "/rig/nobody")), "--set",
                                   kFourSeconds, "--set", "submapper.mount_timeout_s=1"});
  EXPECT_NE(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("waiting for the mount of C1 in S on /rig/nobody"));
  EXPECT_THAT(r.err, HasSubstr("no transform S → C1 on topic '/rig/nobody' after waiting 1000 ms"));
}

}  // namespace
}  // namespace canopy
