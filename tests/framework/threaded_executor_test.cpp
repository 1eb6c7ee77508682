#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "host.hpp"
#include "test_support.hpp"

namespace canopy::detail {
namespace {

using ::testing::HasSubstr;

std::size_t lines_in(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

// With the system clock, a timer-driven source publishes at its rate until the limit.
TEST(ThreadedExecutor, SystemClockTimers) {
  test::TempDir dir;
  auto graph =
      test::build_test_graph(dir,
                             "components:\n"
                             "  src: {type: example.signal, params: {rate_hz: 100}, outputs: {out: /raw}}\n"
                             "  rec: {type: example.recorder, params: {path: " +
                                 (dir.path() / "out.csv").string() + "}, inputs: {in: /raw}}\n");
  StopControl stop;
  const auto summary = run_graph(*graph, stop, ExecutionLimits{std::chrono::milliseconds(500)}, false);
  EXPECT_EQ(summary.ending, Ending::finished);
  EXPECT_TRUE(summary.stuck.empty());
  graph.reset();
  const auto samples = lines_in(dir.read("out.csv")) - 1;
  EXPECT_GE(samples, 30u);  // 50 expected; slack for a loaded CI machine
  EXPECT_LE(samples, 51u);
}

// With clock: sim the owner's steps are paced by realtime_factor; nothing is lost
// on lossless queues, and background job results all arrive.
TEST(ThreadedExecutor, SimClockPacedWithBackgroundJobs) {
  test::TempDir dir;
  auto graph = test::build_test_graph(dir, R"(clock: sim
executor: threaded
realtime_factor: 4
components:
  src:
    type: example.signal
    owns_clock: true
    params: {rate_hz: 100, duration_s: 1.0}
    outputs: {out: /raw}
  work:
    type: test.worker
    params: {background: true, iterations: 1000}
    inputs: {in: /raw}
    outputs: {out: /result}
  stopper: {type: test.stopper, params: {count: 1000000}, inputs: {in: /result}}
)");
  StopControl stop;
  const auto start = std::chrono::steady_clock::now();
  const auto summary = run_graph(*graph, stop, {}, false);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_THAT(summary.reason, HasSubstr("signal duration reached"));
  EXPECT_GT(wall, 0.2);  // 1 s of sim time at 4x
  EXPECT_LT(wall, 2.0);
  const auto stats = topic_stats(*graph);
  ASSERT_EQ(stats.size(), 2u);
  EXPECT_EQ(stats[0].topic, "/raw");
  EXPECT_EQ(stats[0].published, 100u);
  EXPECT_GE(stats[1].published, 95u);  // jobs in flight at the stop may be dropped
}

// A component ending the run stops everything promptly.
TEST(ThreadedExecutor, ComponentRequestsStop) {
  test::TempDir dir;
  auto graph =
      test::build_test_graph(dir,
                             "components:\n"
                             "  src: {type: example.signal, params: {rate_hz: 1000}, outputs: {out: /raw}}\n"
                             "  stopper: {type: test.stopper, params: {count: 20}, inputs: {in: /raw}}\n");
  StopControl stop;
  const auto summary = run_graph(*graph, stop, ExecutionLimits{std::chrono::seconds(10)}, false);
  EXPECT_THAT(summary.reason, HasSubstr("stopper: received 20 messages"));
}

// What a component publishes with its stop request is still delivered, as in lockstep:
// the recorder gets all 20 messages the stopper passed on, the last one sent with the
// request, though its own thread sees the stop at once.
TEST(ThreadedExecutor, MessagesPublishedBeforeTheStopAreDelivered) {
  test::TempDir dir;
  auto graph = test::build_test_graph(
      dir,
      "components:\n"
      "  src: {type: example.signal, params: {rate_hz: 1000}, outputs: {out: /raw}}\n"
      "  stopper: {type: test.stopper, params: {count: 20}, inputs: {in: /raw}, outputs: {passed: /passed}}\n"
      "  rec: {type: example.recorder, params: {path: " +
          (dir.path() / "passed.csv").string() + "}, inputs: {in: /passed}}\n");
  StopControl stop;
  const auto summary = run_graph(*graph, stop, ExecutionLimits{std::chrono::seconds(10)}, false);
  graph.reset();  // closes the recorder's file
  EXPECT_THAT(summary.reason, HasSubstr("stopper: received 20 messages"));
  EXPECT_EQ(lines_in(dir.read("passed.csv")), 21u);  // header + 20
}

}  // namespace
}  // namespace canopy::detail
