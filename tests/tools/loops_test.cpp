// canopy_tools.loops on a hand-written run log and ground truth: a loop is true when the
// motion estimator.vislam measured between its two keyframes agrees with the truth's
// (in the revisited keyframe's body frame), false when it errs by metres.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace canopy {
namespace {

using ::testing::HasSubstr;

TEST(Loops, TellsTrueFromFalseLoopsAgainstTheTruth) {
  test::TempDir run;
  // Flying along W's x at 1 m/s, the body's x turned to W's y (yaw 90°): W's x is the
  // body's -y.
  std::string track = "# timestamp tx ty tz qx qy qz qw\n";
  for (int t = 0; t <= 10; ++t)
    track += std::to_string(t) + " " + std::to_string(t) + " 0 1.5 0 0 0.70710678 0.70710678\n";
  run.write("truth.tum", track);
  run.write(
      "run.log",
      "[8.000000000s info] estimator: loop closed from keyframe 80 (t 8 s) to 20 (t 2 s), measured motion "
      "[0.1 -6.05 0.02] m, yaw 0.5 deg: 40 of 200 matched landmarks agree\n"
      "[9.000000000s info] estimator: loop closed from keyframe 90 (t 9 s) to 10 (t 1 s), measured motion "
      "[0 -5 0] m, yaw 0 deg: 25 of 180 matched landmarks agree\n"
      "[9.500000000s info] estimator: loop closing: 40 keyframes queried, 3 candidates\n");
  const auto r = test::run_program(
      "/usr/bin/python3",
      {"-c", "import sys, json; sys.path.insert(0, '" CANOPY_SOURCE_DIR
             "/tools'); from canopy_tools import loops; "
             "print(json.dumps(loops.evaluate('" +
                 (run.path() / "run.log").string() + "', '" + (run.path() / "truth.tum").string() + "')))"},
      {});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr(R"("closed": 2, "false": 1, "max_error_m": 3.0, "max_error_deg": 0.5)"));
}

}  // namespace
}  // namespace canopy
