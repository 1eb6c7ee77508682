#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "host.hpp"
#include "test_support.hpp"

namespace canopy::detail {
namespace {

using ::testing::HasSubstr;

// Values recorded downstream of test.faulty (which passes on its per-instance
// message count) under the given on_error policy.
std::vector<std::string> faulty_values(const std::string& policy, RunSummary* summary) {
  test::TempDir dir;
  auto graph = test::build_test_graph(
      dir,
      "clock: sim\nexecutor: lockstep\nrealtime_factor: 0\non_error: " + policy +
          "\ncomponents:\n"
          "  src: {type: example.signal, owns_clock: true, params: {rate_hz: 10, duration_s: 0.7}, "
          "outputs: {out: /raw}}\n"
          "  faulty: {type: test.faulty, params: {fail_every: 3}, inputs: {in: /raw}, outputs: {out: /ok}}\n"
          "  rec: {type: example.recorder, params: {path: " +
          (dir.path() / "out.csv").string() + "}, inputs: {in: /ok}}\n");
  StopControl stop;
  *summary = run_graph(*graph, stop, {}, false);
  graph.reset();
  std::istringstream lines(dir.read("out.csv"));
  std::vector<std::string> values;
  std::string line;
  std::getline(lines, line);
  while (std::getline(lines, line)) values.push_back(line.substr(line.find(',') + 1));
  return values;
}

// on_error: stop ends the run as a failure at the first exception.
TEST(FailurePolicy, StopEndsTheRunAsFailed) {
  RunSummary summary;
  EXPECT_EQ(faulty_values("stop", &summary), (std::vector<std::string>{"1", "2"}));
  EXPECT_EQ(summary.ending, Ending::failed);
  EXPECT_THAT(summary.reason, HasSubstr("instance 'faulty' failed in input 'in'"));
}

// on_error: ignore drops the failed message and keeps the instance.
TEST(FailurePolicy, IgnoreKeepsTheInstance) {
  RunSummary summary;
  EXPECT_EQ(faulty_values("ignore", &summary), (std::vector<std::string>{"1", "2", "4", "5", "7"}));
  EXPECT_EQ(summary.ending, Ending::finished);
}

// on_error: restart re-creates the instance from its configuration: its count starts over.
TEST(FailurePolicy, RestartRecreatesTheInstance) {
  RunSummary summary;
  EXPECT_EQ(faulty_values("restart", &summary), (std::vector<std::string>{"1", "2", "1", "2", "1"}));
  EXPECT_EQ(summary.ending, Ending::finished);
}

// A stop() that does not return within stop_timeout_s is reported by name.
TEST(StopTimeout, ReportsTheStuckInstance) {
  test::TempDir dir;
  auto graph = test::build_test_graph(dir,
                                      "stop_timeout_s: 0.2\ncomponents:\n"
                                      "  slow: {type: test.slow_stop, params: {stop_delay_s: 2}}\n");
  StopControl stop;
  const auto start = std::chrono::steady_clock::now();
  const auto summary = run_graph(*graph, stop, ExecutionLimits{std::chrono::milliseconds(100)}, false);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(summary.stuck.size(), 1u);
  EXPECT_THAT(summary.stuck[0], HasSubstr("instance 'slow' (stop() did not return within 200 ms)"));
  EXPECT_LT(wall, 1.0);
  std::this_thread::sleep_for(
      std::chrono::milliseconds(2100));  // let the helper thread finish before `graph` dies
}

}  // namespace
}  // namespace canopy::detail
