// A closed-loop flight on estimator.vislam in mode slam (tests/graphs/forest_slam_flight.yaml,
// out, back and out again over 12 m legs at 2 m/s, with test.loop_log on the estimator's, the
// submapper's and the anchor's outputs). The second outbound leg closes a loop, and the
// update contract holds: the loop's update names the moved keyframes and the loop edge,
// submaps move and the anchored trajectory deforms after it, and no odometry from the
// corrected estimate comes before it; the loops' pose graph is solved in the background
// and merged. Two runs of the same seeds in lockstep give the same bytes, loop closing and
// background solves included (the graph bounds the optimisation by iterations, not time),
// the second with every background job delayed by a random wall time (job_jitter_s).
// At 2 m/s, not the planner's 3, and in forest 2: at 3 m/s the revisit verified 2
// candidates and closed a loop or none depending on the path flown (loop closing at speed
// is issue 18's); at 2 m/s forest 1's revisit verifies 10 of 120 candidates and closes
// 4 loops, forest 2's verifies 20 of 125 and closes 9 (with the four-degree-of-freedom
// verification of issue 19; before it, forest 1 closed one loop or none). Since keypoints
// are tracked as corners only, forest 2 closes 22 loops, with the unmodelled IMU noise below.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace canopy {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr double kFlightTimeout_s = 300;  // about 25 s on an idle 2-core machine

test::ProcessResult fly(const fs::path& out, double job_jitter_s = 0) {
  fs::create_directories(out);
  const fs::path graph = out / "graph.yaml";
  std::ofstream(graph) << "extends: " CANOPY_SOURCE_DIR "/tests/graphs/forest_slam_flight.yaml\n"
                       << "job_jitter_s: " << job_jitter_s << "\n"
                       << "components:\n"
                          "  loop_log:\n"
                          "    type: test.loop_log\n"
                          "    process: autonomy\n"
                          "    params: {path: "
                       << (out / "loop_log.txt").string()
                       << "}\n"
                          "    inputs: {odometry: /estimator/odometry, update: /estimator/update,\n"
                          "             submap_poses: /map/submap_poses, anchored: /anchor/trajectory}\n";
  return test::run_program(
      CANOPY_SOURCE_DIR "/tools/fly",
      {graph.string(), "--out", out.string(), "--no-mesh", "--no-plots", "--set", "mission.distance_m=12",
       "--set", "estimator.loop.min_age_s=8", "--set", "planner.v_max=2", "--set", "sim.forest.seed=2",
       // Unmodelled IMU noise of 5 × the rig's (Table I's way of making drift visible): the
       // first loop then corrects 0.21 m, above the frames' own odometry steps; without
       // it the estimate drifts so little that it corrects 5 cm.
       "--set", "sim.imu.extra_gyro_noise_density=8.484e-4", "--set",
       "sim.imu.extra_accel_noise_density=0.01"},
      {{"CANOPY_PLUGIN_PATH", CANOPY_TEST_PLUGIN_DIR}}, kFlightTimeout_s);
}

struct LoopLine {
  std::string current, revisited;  // keyframe ids
  double corrected_m = 0;
};

// The lines of the estimator's log that report closed loops.
std::vector<LoopLine> loops_in(const std::string& log) {
  std::vector<LoopLine> loops;
  const std::regex loop(
      "estimator: loop closed from keyframe ([0-9]+) \\(t [^)]*\\) to ([0-9]+) \\(t [^)]*\\)[^\n]*?, "
      "corrected "
      "([0-9.e-]+) m");
  for (auto it = std::sregex_iterator(log.begin(), log.end(), loop); it != std::sregex_iterator(); ++it)
    loops.push_back({(*it)[1], (*it)[2], std::stod((*it)[3])});
  return loops;
}

std::vector<std::string> split(const std::string& text, char by) {
  std::vector<std::string> parts;
  std::stringstream in(text);
  for (std::string part; std::getline(in, part, by);) parts.push_back(part);
  return parts;
}

// test.loop_log's lines, each split at spaces.
std::vector<std::vector<std::string>> log_lines(const fs::path& path) {
  std::vector<std::vector<std::string>> lines;
  for (const std::string& line : split(test::read_file(path.string()), '\n'))
    if (!line.empty()) lines.push_back(split(line, ' '));
  return lines;
}

Eigen::Vector3d position(const std::vector<std::string>& fields, std::size_t first) {
  return {std::stod(fields[first]), std::stod(fields[first + 1]), std::stod(fields[first + 2])};
}

// Submap id → position, of a `submaps` line.
std::map<std::string, Eigen::Vector3d> submap_positions(const std::vector<std::string>& fields) {
  std::map<std::string, Eigen::Vector3d> out;
  if (fields[2] == "-") return out;
  for (const std::string& submap : split(fields[2], ',')) {
    const auto parts = split(submap, ':');
    out[parts[0]] = {std::stod(parts[1]), std::stod(parts[2]), std::stod(parts[3])};
  }
  return out;
}

// The update contract of the first loop closure, from test.loop_log's lines.
void expect_update_contract(const std::vector<std::vector<std::string>>& lines, const LoopLine& loop) {
  std::size_t update = lines.size();
  for (std::size_t i = 0; i < lines.size() && update == lines.size(); ++i)
    if (lines[i][0] == "update" && lines[i][2] == "1") update = i;
  ASSERT_LT(update, lines.size()) << "no update with loop_closure set";
  const std::vector<std::string> moved = split(lines[update][3], ',');
  EXPECT_GT(moved.size(), 10u) << "the loop moved only the keyframes " << lines[update][3];
  EXPECT_THAT(moved, ::testing::Contains(loop.current));
  const std::vector<std::string> edges = split(lines[update][4], ',');
  EXPECT_TRUE(std::find(edges.begin(), edges.end(), loop.current + "-" + loop.revisited) != edges.end() ||
              std::find(edges.begin(), edges.end(), loop.revisited + "-" + loop.current) != edges.end())
      << "no loop edge " << loop.current << "-" << loop.revisited << " in " << lines[update][4];

  // Odometry jumps by the correction once, after the update: never before it.
  const double jump_m = 0.5 * loop.corrected_m;
  std::optional<Eigen::Vector3d> previous;
  std::size_t first_jump = lines.size();
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i][0] != "odometry") continue;
    const Eigen::Vector3d p = position(lines[i], 2);
    if (previous && (p - *previous).norm() > jump_m && first_jump == lines.size()) first_jump = i;
    previous = p;
  }
  ASSERT_LT(first_jump, lines.size())
      << "the odometry never jumped by half the " << loop.corrected_m << " m correction";
  EXPECT_GT(first_jump, update) << "corrected odometry came before the loop's update";

  // The next submap poses move submaps; the anchored trajectory of the plan under way deforms.
  std::map<std::string, Eigen::Vector3d> before;
  std::optional<std::vector<std::string>> anchored_before;
  for (std::size_t i = 0; i < update; ++i) {
    if (lines[i][0] == "submaps") before = submap_positions(lines[i]);
    if (lines[i][0] == "anchored") anchored_before = lines[i];
  }
  ASSERT_FALSE(before.empty());
  ASSERT_TRUE(anchored_before.has_value());
  bool submaps_moved = false, deformed = false;
  for (std::size_t i = update + 1; i < lines.size(); ++i) {
    if (lines[i][0] == "submaps" && !submaps_moved) {
      for (const auto& [id, p] : submap_positions(lines[i]))
        if (before.contains(id) && (p - before[id]).norm() > 0.01) submaps_moved = true;
    }
    if (lines[i][0] == "anchored" && lines[i][2] == (*anchored_before)[2] &&
        (position(lines[i], 3) - position(*anchored_before, 3)).norm() > 0.01)
      deformed = true;
  }
  EXPECT_TRUE(submaps_moved) << "no submap moved after the loop closure";
  EXPECT_TRUE(deformed) << "anchor.elastic did not move the end of plan " << (*anchored_before)[2];
}

TEST(ForestSlamFlight, ClosesALoopUnderTheUpdateContractAndTwoLockstepRunsGiveTheSameBytes) {
  test::TempDir dir;
  const fs::path a = dir.path() / "a", b = dir.path() / "b";
  const auto first = fly(a);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const std::string metrics = test::read_file((a / "metrics.json").string());
  EXPECT_THAT(metrics, HasSubstr("\"completed\": true"));
  EXPECT_THAT(metrics, HasSubstr("\"collisions\": 0,"));
  const std::string log = test::read_file((a / "run.log").string());
  const std::vector<LoopLine> loops = loops_in(log);
  ASSERT_FALSE(loops.empty()) << "no loop closed: nothing below would test loop closing";
  expect_update_contract(log_lines(a / "loop_log.txt"), loops.front());
  EXPECT_THAT(log, HasSubstr("estimator: background pose graph of "));
  EXPECT_THAT(log, ::testing::Not(HasSubstr("not merged: the solver failed")));

  const auto second = fly(b, 0.02);
  ASSERT_EQ(second.exit_code, 0) << second.err;
  for (const char* file : {"estimate.tum", "truth.tum", "reference.tum", "loop_log.txt"}) {
    EXPECT_EQ(test::read_file((a / file).string()), test::read_file((b / file).string()))
        << file << " differs between two runs of the same seeds";
  }
}

}  // namespace
}  // namespace canopy
