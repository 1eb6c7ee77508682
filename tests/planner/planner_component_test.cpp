// planner.ompl in a graph: a submap sample it cannot use is dropped with a warning that
// names it and why, and the run goes on (before, OctoMap's reader overflowed the stack
// on a deeply nested stream, and any refusal stopped the run as a failure).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace canopy {
namespace {

using ::testing::HasSubstr;

std::string graph(const std::string& source_params) {
  return std::string(test::kLockstepSettings) + R"(components:
  clock: {type: example.signal, owns_clock: true, params: {duration_s: 1}, outputs: {out: /raw}}
  source: {type: test.submap_source, params: )" +
         source_params + R"(, outputs: {out: /map/submaps}}
  planner:
    type: planner.ompl
    inputs: {goal: /goal, odometry: /odometry, update: /update, submaps: /map/submaps, submap_poses: /poses}
)";
}

TEST(PlannerComponent, DropsASubmapStreamNestingBelowVoxelsAndGoesOn) {
  test::TempDir dir;
  const auto r =
      test::run_canopy({"run", dir.write("g.yaml", graph("{bytes: 4000000, fill: 255, count: 2}"))});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err,
              HasSubstr("dropped submap 7 version 1 (input 'submaps'): OctoMap binary data: the node at "
                        "byte 30 marks a single-voxel child as an inner node"));
  EXPECT_THAT(r.err, HasSubstr("dropped submap 8 version 1"));
  EXPECT_THAT(r.err, HasSubstr("(2 dropped so far)"));
}

TEST(PlannerComponent, DropsASubmapOfAnotherOctreeType) {
  test::TempDir dir;
  const auto r = test::run_canopy({"run", dir.write("g.yaml", graph("{octomap_id: ColorOcTree}"))});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("only binary octomaps of id OcTree are supported, got binary 'ColorOcTree'"));
}

}  // namespace
}  // namespace canopy
