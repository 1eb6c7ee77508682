// A closed-loop flight on estimator.vislam in mode slam (tests/graphs/forest_slam_flight.yaml,
// out, back and out again over 12 m legs): the second outbound leg closes a loop, and two
// runs of the same seeds in lockstep give the same bytes — loop closing included (seeded
// RANSAC, ordered containers, ties broken by id, single-threaded optimisation).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "test_support.hpp"

namespace canopy {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr double kFlightTimeout_s = 300;  // about 25 s on an idle 2-core machine

test::ProcessResult fly(const fs::path& out) {
  return test::run_program(
      CANOPY_SOURCE_DIR "/tools/fly",
      {CANOPY_SOURCE_DIR "/tests/graphs/forest_slam_flight.yaml", "--out", out.string(), "--no-mesh",
       "--no-plots", "--set", "mission.distance_m=12", "--set", "estimator.loop.min_age_s=8"},
      {}, kFlightTimeout_s);
}

// The lines of the log that report closed loops.
std::vector<std::string> loop_lines(const std::string& log) {
  std::vector<std::string> lines;
  const std::regex loop("estimator: loop closed from keyframe [^\n]*");
  for (auto it = std::sregex_iterator(log.begin(), log.end(), loop); it != std::sregex_iterator(); ++it)
    lines.push_back(it->str());
  return lines;
}

TEST(ForestSlamFlight, ClosesALoopAndTwoLockstepRunsGiveTheSameBytes) {
  test::TempDir dir;
  const fs::path a = dir.path() / "a", b = dir.path() / "b";
  const auto first = fly(a);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const std::string metrics = test::read_file((a / "metrics.json").string());
  EXPECT_THAT(metrics, HasSubstr("\"completed\": true"));
  EXPECT_THAT(metrics, HasSubstr("\"collisions\": 0,"));
  const std::vector<std::string> loops = loop_lines(test::read_file((a / "run.log").string()));
  ASSERT_FALSE(loops.empty()) << "no loop closed: the runs below would not compare loop closing";

  const auto second = fly(b);
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_EQ(loop_lines(test::read_file((b / "run.log").string())), loops);
  for (const char* file : {"estimate.tum", "truth.tum", "reference.tum"}) {
    EXPECT_EQ(test::read_file((a / file).string()), test::read_file((b / file).string()))
        << file << " differs between two runs of the same seeds";
  }
}

}  // namespace
}  // namespace canopy
