#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "host.hpp"
#include "test_support.hpp"

namespace canopy::detail {
namespace {

using ::testing::HasSubstr;

// A clock-owning seeded source, seeded work (optionally in background jobs with
// random wall-clock delays: the graph's job_jitter_s), a timer-driven output, and two recorders.
std::string worker_graph(const test::TempDir& dir, bool background) {
  std::ostringstream yaml;
  yaml << "clock: sim\nexecutor: lockstep\nrealtime_factor: 0\njob_jitter_s: " << (background ? 0.0003 : 0)
       << "\ncomponents:\n"
       << "  src:\n    type: example.signal\n    owns_clock: true\n"
       << "    params: {rate_hz: 100, noise_stddev: 0.3, seed: 11, duration_s: 1.0}\n"
       << "    outputs: {out: /raw}\n"
       << "  work:\n    type: test.worker\n"
       << "    params: {seed: 5, iterations: 2000, background: " << (background ? "true" : "false") << "}\n"
       << "    inputs: {in: /raw}\n    outputs: {out: /result, ticks: /ticks}\n"
       << "  avg: {type: example.moving_average, inputs: {in: /result}, outputs: {out: /smooth}}\n"
       << "  rec_smooth: {type: example.recorder, params: {path: " << (dir.path() / "smooth.csv").string()
       << "}, inputs: {in: /smooth}}\n"
       << "  rec_ticks: {type: example.recorder, params: {path: " << (dir.path() / "ticks.csv").string()
       << "}, inputs: {in: /ticks}}\n";
  return yaml.str();
}

struct Outputs {
  std::string smooth, ticks;
  RunSummary summary;
};

Outputs run_worker_graph(bool background) {
  test::TempDir dir;
  auto graph = test::build_test_graph(dir, worker_graph(dir, background));
  StopControl stop;
  Outputs outputs;
  outputs.summary = run_graph(*graph, stop, {}, false);
  graph.reset();  // closes the recorders' files
  outputs.smooth = dir.read("smooth.csv");
  outputs.ticks = dir.read("ticks.csv");
  return outputs;
}

// Two runs of the same seeded graph write identical bytes.
TEST(LockstepExecutor, SeededRunsAreByteIdentical) {
  const auto first = run_worker_graph(false);
  const auto second = run_worker_graph(false);
  EXPECT_EQ(first.summary.ending, Ending::finished);
  EXPECT_THAT(first.summary.reason, HasSubstr("signal duration reached"));
  EXPECT_EQ(std::count(first.smooth.begin(), first.smooth.end(), '\n'), 101);  // header + 1 s at 100 Hz
  EXPECT_EQ(first.smooth, second.smooth);
  EXPECT_EQ(first.ticks, second.ticks);
}

// Background jobs finishing in random wall-clock order still give identical bytes,
// and the same results as doing the work inline.
TEST(LockstepExecutor, BackgroundJobsAreDeterministic) {
  const auto first = run_worker_graph(true);
  const auto second = run_worker_graph(true);
  const auto inline_work = run_worker_graph(false);
  EXPECT_EQ(first.smooth, second.smooth);
  EXPECT_EQ(first.smooth, inline_work.smooth);
  EXPECT_EQ(first.ticks, second.ticks);
}

// Timers fire at exact multiples of their period on the sim clock.
TEST(LockstepExecutor, TimersFireOnSimTime) {
  const auto outputs = run_worker_graph(false);
  std::istringstream lines(outputs.ticks);
  std::string line;
  std::getline(lines, line);  // header
  int count = 0;
  while (std::getline(lines, line)) {
    ++count;
    const std::int64_t stamp = std::stoll(line.substr(0, line.find(',')));
    EXPECT_EQ(stamp, count * 7'000'000) << line;
  }
  EXPECT_EQ(count, 1000 / 7);  // up to the last step before 1 s
}

// A duration limit ends a run whose components never would.
TEST(LockstepExecutor, DurationLimit) {
  test::TempDir dir;
  auto graph =
      test::build_test_graph(dir,
                             "clock: sim\nexecutor: lockstep\nrealtime_factor: 0\ncomponents:\n"
                             "  src: {type: example.signal, owns_clock: true, outputs: {out: /raw}}\n");
  StopControl stop;
  const auto summary = run_graph(*graph, stop, ExecutionLimits{std::chrono::seconds(2)}, false);
  EXPECT_EQ(summary.ending, Ending::finished);
  EXPECT_EQ(summary.reason, "reached the run's duration limit");
  EXPECT_EQ(graph->bus->topics()[0]->published(), 200u);
}

// What a component publishes with its stop request is still delivered: the recorder
// gets all 20 messages the stopper passed on, the last one sent with the request.
TEST(LockstepExecutor, MessagesPublishedBeforeTheStopAreDelivered) {
  test::TempDir dir;
  auto graph = test::build_test_graph(
      dir,
      "clock: sim\nexecutor: lockstep\nrealtime_factor: 0\ncomponents:\n"
      "  src: {type: example.signal, owns_clock: true, outputs: {out: /raw}}\n"
      "  rec: {type: example.recorder, params: {path: " +
          (dir.path() / "passed.csv").string() +
          "}, inputs: {in: /passed}}\n"  // before the stopper: its turn has passed at the stop
          "  stopper: {type: test.stopper, params: {count: 20}, inputs: {in: /raw}, outputs: {passed: "
          "/passed}}\n");
  StopControl stop;
  const auto summary = run_graph(*graph, stop, {}, false);
  graph.reset();  // closes the recorder's file
  EXPECT_EQ(summary.reason, "stopper: received 20 messages");
  const std::string csv = dir.read("passed.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 21) << csv;  // header + 20
}

// realtime_factor paces sim time against the wall clock.
TEST(LockstepExecutor, RealtimeFactorPaces) {
  test::TempDir dir;
  auto graph = test::build_test_graph(dir,
                                      "clock: sim\nexecutor: lockstep\nrealtime_factor: 2\ncomponents:\n"
                                      "  src:\n    type: example.signal\n    owns_clock: true\n"
                                      "    params: {duration_s: 0.6}\n    outputs: {out: /raw}\n");
  StopControl stop;
  const auto start = std::chrono::steady_clock::now();
  run_graph(*graph, stop, {}, false);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_GT(wall, 0.28);
  EXPECT_LT(wall, 1.5);
}

}  // namespace
}  // namespace canopy::detail
