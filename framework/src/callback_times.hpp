// How long each kind of callback of one component takes (input port, timer, clock
// step, background job): count, mean, median and maximum of the wall-clock durations,
// and the CPU time its thread spent in them (what a core budget counts: a callback
// waiting for a lock or preempted takes wall time, not CPU). Stages, measured inside
// callbacks, carry no CPU time so that summing a component's CPU counts nothing twice.
// Thread-safe, because background jobs finish on worker threads. The median comes
// from a log-spaced histogram (10 bins per decade: within ±12 % of the true value), clamped to the
// smallest and largest durations seen.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace canopy::detail {

struct CallbackTimeRow {
  std::string callback;  // "input 'depth'", "timer 'plan'", "background job 'plan' (worker)", ...
  std::uint64_t count = 0;
  double mean_ms = 0;
  double p50_ms = 0;
  double max_ms = 0;
  double total_ms = 0;
  std::optional<double> cpu_ms;  // total, of the rows recorded with CPU time
};

// CPU time the calling thread has used so far [s].
double thread_cpu_seconds();

class CallbackTimes {
 public:
  void record(const std::string& callback, double seconds, std::optional<double> cpu_seconds = std::nullopt);
  // In the order the callbacks first ran.
  std::vector<CallbackTimeRow> rows() const;

 private:
  static constexpr int kBinsPerDecade = 10;
  static constexpr int kBins = 9 * kBinsPerDecade;  // 1e-7 s .. 1e2 s
  struct Entry {
    std::string callback;
    std::uint64_t count = 0;
    double total_s = 0;
    double min_s = 0;
    double max_s = 0;
    std::optional<double> cpu_s;
    std::array<std::uint64_t, kBins> histogram{};
  };
  static double median_s(const Entry& entry);

  mutable std::mutex mutex_;
  std::vector<Entry> entries_;
};

// Starts a callback's wall and thread-CPU clocks; record() files both under its name.
class CallbackStopwatch {
 public:
  CallbackStopwatch() : wall_(std::chrono::steady_clock::now()), cpu_s_(thread_cpu_seconds()) {}
  void record(CallbackTimes& times, const std::string& callback) const {
    times.record(callback, std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_).count(),
                 thread_cpu_seconds() - cpu_s_);
  }

 private:
  std::chrono::steady_clock::time_point wall_;
  double cpu_s_;
};

}  // namespace canopy::detail
