// tools/diagnose (canopy_tools.diagnosis) on a hand-written run folder: the loop
// closures it measures the reference error after are those of either estimator's log.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace canopy {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// A completed 10 s hover at (0, 0, 1.5) whose estimate and reference agree with the truth.
void write_hover(const test::TempDir& run, const std::string& log) {
  run.write("metrics.json",
            R"({"mission": {"completed": true, "collisions": 0, "goals_reached": 1, "goals_total": 1},
                "speed": {"max": 0.0, "mean": 0.0}})");
  std::string track = "# timestamp tx ty tz qx qy qz qw\n";
  for (int t = 0; t <= 10; ++t) track += std::to_string(t) + " 0 0 1.5 0 0 0 1\n";
  for (const char* name : {"truth.tum", "estimate.tum", "reference.tum"}) run.write(name, track);
  run.write("trees.csv", "x,y,radius\n5,5,0.2\n");
  run.write("run.log", log);
}

TEST(Diagnosis, CountsTheLoopClosuresOfTheDriftStandInAndOfVislam) {
  test::TempDir run;
  write_hover(run,
              "[2.000000000s info] estimator: loop closure: 12 states re-estimated, drift now 0.1 m\n"
              "[4.000000000s info] estimator: loop closed from keyframe 534 to 58: 84 of 97 matches agree\n"
              "[6.000000000s warn] estimator: loop from keyframe 540 to 60 refused by the drift budget\n"
              "[9.000000000s info] estimator: loop closing: 40 keyframes queried, 3 candidates\n");
  const auto r = test::run_program(CANOPY_SOURCE_DIR "/tools/diagnose", {run.path().string()}, {});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr(R"("loop_closures": [{"t": 2.0, "mean_m": 0.0, "max_m": 0.0}, )"
                               R"({"t": 4.0, "mean_m": 0.0, "max_m": 0.0}])"));
  EXPECT_THAT(r.out, HasSubstr(R"("completed": true)"));
  EXPECT_THAT(r.out, Not(HasSubstr(R"("t": 6.0)")));
}

}  // namespace
}  // namespace canopy
