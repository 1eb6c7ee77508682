// The `canopy` executable as a user runs it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>

#include "test_support.hpp"

namespace canopy {
namespace {

using ::testing::ContainsRegex;
using ::testing::HasSubstr;

TEST(Cli, HelpEverywhere) {
  const auto top = test::run_canopy({"--help"});
  EXPECT_EQ(top.exit_code, 0);
  EXPECT_THAT(top.out, HasSubstr("run "));
  for (const std::string command : {"run", "check", "components", "graph", "bench"}) {
    const auto r = test::run_canopy({command, "--help"});
    EXPECT_EQ(r.exit_code, 0) << command;
    EXPECT_THAT(r.out, HasSubstr("usage: canopy " + command)) << command;
  }
  EXPECT_EQ(test::run_canopy({"fly"}).exit_code, 2);
  const auto bad_option = test::run_canopy({"run", "x.yaml", "--frobnicate"});
  EXPECT_EQ(bad_option.exit_code, 2);
  EXPECT_THAT(bad_option.err, HasSubstr("unknown option '--frobnicate'"));
}

TEST(Cli, ComponentsListsAndDescribesTypes) {
  const auto list = test::run_canopy({"components"});
  EXPECT_EQ(list.exit_code, 0);
  EXPECT_THAT(list.out, HasSubstr("example.signal — Seeded noisy sine wave source"));
  EXPECT_THAT(list.out, HasSubstr("test.worker"));
  const auto one = test::run_canopy({"components", "example.moving_average"});
  EXPECT_EQ(one.exit_code, 0);
  EXPECT_THAT(one.out, HasSubstr("in: canopy_msgs/msg/ScalarStamped, queue 100 drop_oldest"));
  EXPECT_THAT(one.out, HasSubstr("window: int = 5  (in [1, 100000])"));
  const auto unknown = test::run_canopy({"components", "example.sgnal"});
  EXPECT_NE(unknown.exit_code, 0);
  EXPECT_THAT(unknown.err, HasSubstr("known types: example.signal"));
}

// `check` on a broken graph names each problem with file:line:column and exits 3.
TEST(Cli, CheckReportsEveryError) {
  test::TempDir dir;
  const auto path = dir.write("broken.yaml", R"(components:
  src:
    type: example.signal
    params: {rate_hz: 0}
    outputs: {out: /raw}
  avg: {type: example.moving_averag, inputs: {in: /raw}}
  rec: {type: example.recorder}
)");
  const auto r = test::run_canopy({"check", path});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err,
              HasSubstr(path + ":4:23: error: parameter 'rate_hz' of instance 'src' (type example.signal) "
                               "must be in [0.001, 1e+06], got 0"));
  EXPECT_THAT(r.err, HasSubstr(path + ":6:15: error: unknown component type 'example.moving_averag'"));
  EXPECT_THAT(r.err, HasSubstr(path + ":7:3: error: required input 'in'"));
  EXPECT_THAT(r.err, HasSubstr("3 errors, nothing was run"));
  const auto good = test::run_canopy({"check", std::string(CANOPY_SOURCE_DIR) + "/launch/signal_demo.yaml"});
  EXPECT_EQ(good.exit_code, 0) << good.err;
  EXPECT_THAT(good.out, HasSubstr("ok (3 components, 2 topics)"));
}

// Every graph a user is pointed to in launch/ passes `canopy check`, run from the
// repository root as the README does (test::run_canopy runs there; paths in the graphs
// are relative to it). Graphs that read the reference data are skipped, by name, when
// ../shared/data is absent.
TEST(Cli, EveryLaunchGraphChecks) {
  const std::filesystem::path root(CANOPY_SOURCE_DIR);
  const bool have_data = std::filesystem::is_directory(root / "../shared/data");
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(root / "launch")) {
    if (entry.path().extension() != ".yaml") continue;
    const std::string relative = "launch/" + entry.path().filename().string();
    if (!have_data && test::read_file(entry.path().string()).find("../shared/data") != std::string::npos) {
      std::cout << "skipped " << relative << ": it reads ../shared/data, which is not here\n";
      continue;
    }
    const auto r = test::run_canopy({"check", relative});
    EXPECT_EQ(r.exit_code, 0) << relative << "\n" << r.err;
    EXPECT_THAT(r.out, HasSubstr(relative + ": ok (")) << r.out;
    ++checked;
  }
  EXPECT_GE(checked, 10);
}

TEST(Cli, RunWithOverridesIsRepeatable) {
  test::TempDir dir;
  const std::string graph = std::string(CANOPY_SOURCE_DIR) + "/launch/signal_demo.yaml";
  const auto a =
      test::run_canopy({"run", graph, "--set", "recorder.path=" + (dir.path() / "a.csv").string()});
  const auto b =
      test::run_canopy({"run", graph, "--set", "recorder.path=" + (dir.path() / "b.csv").string()});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(dir.read("a.csv"), dir.read("b.csv"));
  EXPECT_THAT(a.err, HasSubstr("/signal/raw"));  // the statistics table at shutdown
  const auto bad = test::run_canopy({"run", graph, "--set", "smoother.window=0"});
  EXPECT_EQ(bad.exit_code, 3);
  EXPECT_THAT(bad.err, HasSubstr("--set smoother.window=0: error: parameter 'window'"));
}

// Byte-identical output across two processes with background jobs and random delays.
TEST(Cli, LockstepWithBackgroundJobsIsRepeatable) {
  test::TempDir dir;
  const auto graph = dir.write("g.yaml", R"(clock: sim
executor: lockstep
realtime_factor: 0
job_jitter_s: 0.0002
components:
  src: {type: example.signal, owns_clock: true, params: {noise_stddev: 1, duration_s: 2}, outputs: {out: /raw}}
  work: {type: test.worker, params: {background: true}, inputs: {in: /raw}, outputs: {out: /r}}
  rec: {type: example.recorder, inputs: {in: /r}}
)");
  const auto a = test::run_canopy({"run", graph});
  const auto b = test::run_canopy({"run", graph});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(std::count(a.out.begin(), a.out.end(), '\n'), 201);
  EXPECT_EQ(a.out, b.out);
}

// graph_time_s is how much graph time the run spanned, on the system clock too (not the
// epoch's seconds: a CPU budget per graph second divided by those was 0).
TEST(Cli, StatisticsJsonSpansTheRunOnTheSystemClock) {
  test::TempDir dir;
  const auto graph = dir.write("g.yaml", R"(graph: timed
clock: system
executor: threaded
components:
  src: {type: example.signal, outputs: {out: /raw}}
  rec: {type: example.recorder, inputs: {in: /raw}}
)");
  const auto stats = (dir.path() / "stats.json").string();
  const auto r = test::run_canopy({"run", graph, "--duration", "1", "--stats-json", stats});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string json = dir.read("stats.json");
  const auto at = json.find("\"graph_time_s\":");
  ASSERT_NE(at, std::string::npos) << json;
  const double graph_time_s = std::stod(json.substr(at + 15));
  EXPECT_GE(graph_time_s, 0.9) << json;
  EXPECT_LT(graph_time_s, 30) << json;
}

// --stats-json: what ran, for how long, and how long each kind of callback took.
TEST(Cli, RunWritesStatisticsJson) {
  test::TempDir dir;
  const auto graph = dir.write("g.yaml", R"(graph: timed
clock: sim
executor: lockstep
realtime_factor: 0
components:
  src: {type: example.signal, owns_clock: true, params: {duration_s: 2}, outputs: {out: /raw}}
  work: {type: test.worker, params: {background: true}, inputs: {in: /raw}, outputs: {out: /r}}
  rec: {type: example.recorder, inputs: {in: /r}}
)");
  const auto stats = (dir.path() / "stats.json").string();
  const auto r = test::run_canopy({"run", graph, "--stats-json", stats});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string json = dir.read("stats.json");
  EXPECT_THAT(json, HasSubstr("{\"graph\":\"timed\",\"process\":"));
  EXPECT_THAT(json, ContainsRegex("\"graph_time_s\":2(\\.0+)?,"));
  EXPECT_THAT(json, ContainsRegex("\"peak_rss_bytes\":[1-9][0-9]{5,}"));
  EXPECT_THAT(json, HasSubstr("\"instance\":\"work\",\"type\":\"test.worker\",\"callback\":\"input 'in'\","
                              "\"count\":200,"));
  EXPECT_THAT(json, HasSubstr("(worker)"));
  EXPECT_THAT(json, ContainsRegex("\"callback\":\"input 'in'\",[^}]*\"cpu_ms\":[0-9.e-]+\\}"));
  EXPECT_THAT(json, HasSubstr("{\"instance\":\"src\",\"type\":\"example.signal\",\"params\":{"));
  EXPECT_THAT(json, HasSubstr("\"duration_s\":2}"));
  EXPECT_THAT(json, HasSubstr("{\"topic\":\"/raw\",\"type\":"));
  EXPECT_THAT(r.err, ContainsRegex("work +input 'in' +200"));  // and the table at the end
  const auto bad =
      test::run_canopy({"run", graph, "--stats-json", (dir.path() / "no/such/dir.json").string()});
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_THAT(bad.err, HasSubstr("cannot write the run statistics"));
}

// Ctrl-C stops a running graph cleanly within a second, with exit code 130.
TEST(Cli, SigintStopsWithinOneSecond) {
  test::TempDir dir;
  const auto graph = dir.write("forever.yaml", R"(components:
  src: {type: example.signal, params: {rate_hz: 500}, outputs: {out: /raw}}
  work: {type: test.worker, params: {background: true}, inputs: {in: /raw}, outputs: {out: /r}}
  avg: {type: example.moving_average, inputs: {in: /r}}
)");
  const auto r = test::run_canopy({"run", graph}, /*interrupt_after_s=*/0.7);
  EXPECT_EQ(r.exit_code, 130) << r.err;
  EXPECT_LT(r.seconds_after_signal, 1.0);
  EXPECT_THAT(r.err, HasSubstr("ended: received SIGINT"));
}

// A component whose stop() hangs is named, and the process still exits promptly.
TEST(Cli, HangingStopIsReportedByName) {
  test::TempDir dir;
  const auto graph = dir.write("slow.yaml",
                               "stop_timeout_s: 0.3\ncomponents:\n"
                               "  stubborn: {type: test.slow_stop, params: {stop_delay_s: 30}}\n");
  const auto r = test::run_canopy({"run", graph}, /*interrupt_after_s=*/0.3);
  EXPECT_EQ(r.exit_code, 130);
  EXPECT_LT(r.seconds_after_signal, 1.0);
  EXPECT_THAT(r.err, HasSubstr("did not stop in time: instance 'stubborn'"));
}

TEST(Cli, FailureExitCode) {
  test::TempDir dir;
  const auto graph = dir.write("fail.yaml", R"(clock: sim
executor: lockstep
realtime_factor: 0
components:
  src: {type: example.signal, owns_clock: true, params: {duration_s: 1}, outputs: {out: /raw}}
  faulty: {type: test.faulty, inputs: {in: /raw}}
)");
  const auto r = test::run_canopy({"run", graph});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err,
              ContainsRegex("instance 'faulty' \\(type test.faulty\\) threw in input 'in' on the message "
                            "published at 0.020000000s \\(stamp 0.020000000s\\): deliberate failure #3"));
}

TEST(Cli, GraphDot) {
  const auto r =
      test::run_canopy({"graph", std::string(CANOPY_SOURCE_DIR) + "/launch/signal_demo.yaml", "--dot"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("digraph \"signal_demo\""));
  EXPECT_THAT(r.out, HasSubstr("\"source\" -> \"/signal/raw\" [label=\"out\"];"));
  EXPECT_THAT(r.out, HasSubstr("\"/signal/raw\" -> \"smoother\" [label=\"in\"];"));
}

// The transport benchmark prints one JSON object per case with the contracted keys.
TEST(Cli, BenchTransportJson) {
  const auto r = test::run_canopy({"bench", "transport", "--messages", "50"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // intra: 2 executors x 2 sizes x {1, 3} subscribers; dds: {shm, udp} x 2 sizes
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 12);
  EXPECT_THAT(r.out,
              ContainsRegex("\\{\"bench\":\"transport\",\"transport\":\"intra\",\"executor\":\"threaded\","
                            "\"bytes\":1048576,\"subscribers\":3,\"samples\":150,\"p50_us\":[0-9.e+-]+,"
                            "\"p99_us\":[0-9.e+-]+,\"msgs_per_s\":[0-9.e+-]+\\}"));
  EXPECT_THAT(r.out, HasSubstr("{\"bench\":\"transport\",\"transport\":\"intra\",\"executor\":\"lockstep\","
                               "\"bytes\":64,\"subscribers\":1,\"samples\":50,"));
  EXPECT_THAT(r.out, HasSubstr("{\"bench\":\"transport\",\"transport\":\"dds_shm\",\"bytes\":1048576,"
                               "\"subscribers\":1,\"samples\":50,"));
  EXPECT_THAT(r.out, HasSubstr("{\"bench\":\"transport\",\"transport\":\"dds_udp\",\"bytes\":64,"));
}

}  // namespace
}  // namespace canopy
