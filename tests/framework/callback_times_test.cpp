#include "callback_times.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>
#include <vector>

namespace canopy::detail {
namespace {

TEST(CallbackTimes, CountsMeanMedianAndMaximumPerCallback) {
  CallbackTimes times;
  for (int i = 1; i <= 99; ++i) times.record("input 'depth'", i * 1e-3);  // 1..99 ms
  times.record("timer 'plan'", 0.5);
  const auto rows = times.rows();
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].callback, "input 'depth'");  // first seen first
  EXPECT_EQ(rows[0].count, 99u);
  EXPECT_NEAR(rows[0].mean_ms, 50.0, 1e-9);
  EXPECT_NEAR(rows[0].total_ms, 4950.0, 1e-6);
  EXPECT_NEAR(rows[0].p50_ms, 50.0, 50.0 * 0.13);  // histogram bins are 26 % wide
  EXPECT_DOUBLE_EQ(rows[0].max_ms, 99.0);
  EXPECT_EQ(rows[1].count, 1u);
  EXPECT_DOUBLE_EQ(rows[1].p50_ms, 500.0);  // a median lies between the extremes
}

TEST(CallbackTimes, OutOfRangeDurationsLandInTheEndBins) {
  CallbackTimes times;
  times.record("tiny", 0.0);
  times.record("huge", 1e4);
  const auto rows = times.rows();
  EXPECT_DOUBLE_EQ(rows[0].p50_ms, 0.0);
  EXPECT_DOUBLE_EQ(rows[1].max_ms, 1e7);
  EXPECT_LE(rows[1].p50_ms, 1e7);
}

TEST(CallbackTimes, RecordsFromManyThreads) {
  CallbackTimes times;
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&] {
      for (int i = 0; i < 1000; ++i) times.record("job", 1e-4);
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(times.rows().at(0).count, 4000u);
}

// CPU time sums per callback; a row recorded without it (a stage) has none.
TEST(CallbackTimes, SumsCpuTimeAndStagesHaveNone) {
  CallbackTimes times;
  times.record("input 'depth'", 0.010, 0.008);
  times.record("input 'depth'", 0.020, 0.004);
  times.record("stage 'integration'", 0.015);
  const auto rows = times.rows();
  ASSERT_EQ(rows.size(), 2u);
  ASSERT_TRUE(rows[0].cpu_ms.has_value());
  EXPECT_NEAR(*rows[0].cpu_ms, 12.0, 1e-9);
  EXPECT_FALSE(rows[1].cpu_ms.has_value());
}

// The thread's CPU clock runs while it computes, not while it sleeps.
TEST(CallbackTimes, ThreadCpuTimeCountsWorkNotSleep) {
  const double before_sleep = thread_cpu_seconds();
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const double slept = thread_cpu_seconds() - before_sleep;
  const auto spin_until = std::chrono::steady_clock::now() + std::chrono::milliseconds(50);
  const double before_spin = thread_cpu_seconds();
  volatile double sink = 0;
  while (std::chrono::steady_clock::now() < spin_until) sink = sink + 1;
  const double spun = thread_cpu_seconds() - before_spin;
  EXPECT_LT(slept, 0.01);
  EXPECT_GT(spun, 0.01);  // at least a fifth of the 50 ms even on a loaded machine
}

}  // namespace
}  // namespace canopy::detail
