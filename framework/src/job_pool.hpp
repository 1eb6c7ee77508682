// Worker threads for components' background jobs. Jobs run in submission order,
// `workers` at a time, each after a random sleep of up to `jitter` (a graph's
// job_jitter_s). Shutdown waits a bounded time and reports what is still running.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace canopy::detail {

class JobPool {
 public:
  explicit JobPool(unsigned workers, std::chrono::nanoseconds jitter = {});
  ~JobPool();
  JobPool(const JobPool&) = delete;
  JobPool& operator=(const JobPool&) = delete;

  void submit(std::string label, std::function<void()> job);
  // Stops taking jobs, drops queued ones, waits for running ones up to `timeout`.
  // Returns the labels of jobs still running then (their threads are left behind).
  std::vector<std::string> shutdown(std::chrono::milliseconds timeout);

 private:
  struct State;
  std::shared_ptr<State> state_;
  bool shut_down_ = false;
};

}  // namespace canopy::detail
