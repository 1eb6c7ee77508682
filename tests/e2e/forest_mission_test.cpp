// The forest missions as a user flies them: tools/fly on launch/forest_mission.yaml (the
// graph tools/demo flies, on estimator.vislam in mode slam, with a shorter modified
// lawnmower) writes its results folder with
// metrics.json, trajectories, world, map, plots and report; and the same seeded run twice
// gives the same bytes. (The two-process graph: forest_two_process_test.cpp.)
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "test_support.hpp"

namespace canopy {
namespace {

namespace fs = std::filesystem;
using ::testing::ContainsRegex;
using ::testing::HasSubstr;
using ::testing::Not;

constexpr double kFlightTimeout_s = 600;  // a few minutes on a busy 2-core machine

// Four goals, about 35 m (two lanes of 12 m, 4 m apart, and back over the first):
// long enough to build submaps and plan, short enough for CI.
const std::vector<std::string> kShortLawnmower = {
    "--set", "mission.length_m=12", "--set", "mission.width_m=4", "--set", "mission.lane_spacing_m=4"};

std::string read(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

test::ProcessResult fly(const fs::path& out, std::vector<std::string> extra = {}) {
  std::vector<std::string> args = {CANOPY_SOURCE_DIR "/launch/forest_mission.yaml", "--out", out.string()};
  args.insert(args.end(), kShortLawnmower.begin(), kShortLawnmower.end());
  args.insert(args.end(), extra.begin(), extra.end());
  return test::run_program(CANOPY_SOURCE_DIR "/tools/fly", args, {}, kFlightTimeout_s);
}

// An object-valued key of metrics.json with its value (objects nested in it included).
std::regex json_section(const std::string& key) {
  return std::regex("\"" + key + "\": \\{[^{}]*(\\{[^{}]*\\}[^{}]*)*\\}");
}

// metrics.json without what depends on the machine's speed and load.
std::string without_wall_clock_fields(std::string json) {
  for (const char* key : {"wall_s", "real_time_factor", "peak_rss_bytes"}) {
    json = std::regex_replace(json, std::regex("\"" + std::string(key) + "\": [0-9.e+-]+"), "");
  }
  for (const char* key : {"timing_ms", "autonomy_cpu"})
    json = std::regex_replace(json, json_section(key), "");
  return json;
}

// The autonomy_cpu section of metrics.json (empty when there is none).
std::string autonomy_cpu_section(const std::string& metrics) {
  std::smatch m;
  return std::regex_search(metrics, m, json_section("autonomy_cpu")) ? m.str() : "";
}

TEST(ForestMission, FliesAndWritesTheResultsFolderTheSameWayTwice) {
  test::TempDir dir;
  const auto first = fly(dir.path() / "a");
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_THAT(first.err, HasSubstr("recorder: flown"));  // the progress line
  const fs::path a = dir.path() / "a";
  for (const char* file : {"metrics.json", "stats.json", "flight.json", "truth.tum", "estimate.tum",
                           "reference.tum", "keyframes.tum", "trees.csv", "world.ply", "map.ply",
                           "overhead.png", "speed.png", "error.png", "report.html", "run.log"}) {
    EXPECT_TRUE(fs::exists(a / file)) << file;
  }
  const std::string metrics = read(a / "metrics.json");
  EXPECT_THAT(metrics, HasSubstr("\"completed\": true"));
  EXPECT_THAT(metrics, HasSubstr("\"collisions\": 0,"));
  EXPECT_THAT(metrics, HasSubstr("\"goals_reached\": 4,"));
  EXPECT_THAT(metrics, HasSubstr("\"goals_total\": 4,"));
  EXPECT_THAT(metrics, HasSubstr("\"graph\": \"forest_mission\""));
  EXPECT_THAT(metrics, HasSubstr("\"sim.forest.seed\": 1"));
  for (const char* key :
       {"\"distance_m\"", "\"duration_sim_s\"", "\"real_time_factor\"", "\"q25\"", "\"q75\"", "\"rmse_m\"",
        "\"completeness_0.2\"", "\"completeness_0.5\"", "\"memory_bytes\"", "\"submaps\"", "\"integration\"",
        "\"depth\"", "\"anchoring\"", "\"planning\"", "\"submap_pose_update\"", "\"peak_rss_bytes\"",
        "\"keyframes_rmse_m\""}) {
    EXPECT_THAT(metrics, HasSubstr(key));
  }
  EXPECT_THAT(metrics, ContainsRegex("\"loops\": \\{\\s+\"closed\": [0-9]+,\\s+\"false\": 0,"));
  // The autonomy's CPU budget: its instances, not the simulator's or the recorder's.
  const std::string cpu = autonomy_cpu_section(metrics);
  EXPECT_THAT(cpu, ContainsRegex("\"core_s_per_s\": [0-9]"));
  for (const char* instance :
       {"\"estimator\"", "\"depth\"", "\"submapper\"", "\"planner\"", "\"controller\""})
    EXPECT_THAT(cpu, HasSubstr(instance));
  EXPECT_THAT(cpu, Not(HasSubstr("\"sim\"")));
  EXPECT_THAT(cpu, Not(HasSubstr("\"recorder\"")));
  EXPECT_THAT(read(a / "truth.tum"), HasSubstr("# timestamp tx ty tz qx qy qz qw\n"));

  const auto second = fly(dir.path() / "b");
  ASSERT_EQ(second.exit_code, 0) << second.err;
  const fs::path b = dir.path() / "b";
  for (const char* file : {"truth.tum", "estimate.tum", "reference.tum", "map.ply"}) {
    EXPECT_EQ(read(a / file), read(b / file)) << file << " differs between two runs of the same seed";
  }
  EXPECT_EQ(without_wall_clock_fields(metrics), without_wall_clock_fields(read(b / "metrics.json")));
}

// The default mission with another camera and nothing else changed: a rig file with 4×
// the pixels, twice the focal length, a shorter baseline, pitched 10° down. The depth,
// the map and the estimator take the camera from the messages (their log lines say what
// they received), and the flight still completes without a collision.
TEST(ForestMission, FliesWithAnotherRigFile) {
  test::TempDir dir;
  const std::string rig = test::write_rig(
      dir, {.width = 640, .height = 480, .focal_px = 380, .pitch_down_deg = 10, .baseline_m = 0.08});
  const auto r = fly(dir.path() / "run", {"--set", "sim.rig=" + rig});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string log = read(dir.path() / "run" / "run.log");
  EXPECT_THAT(log, HasSubstr("submapper: integrating the depth of C1: 640×480, f 380 px, up to 6.5 m, "
                             "optical axis in S (0.985, 0, -0.174)"));
  EXPECT_THAT(log, HasSubstr("estimator: camera 640×480, f 380 px, baseline 0.08 m"));
  const std::string metrics = read(dir.path() / "run" / "metrics.json");
  EXPECT_THAT(metrics, HasSubstr("\"completed\": true"));
  EXPECT_THAT(metrics, HasSubstr("\"collisions\": 0,"));
}

}  // namespace
}  // namespace canopy
