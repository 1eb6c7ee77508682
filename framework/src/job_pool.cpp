#include "job_pool.hpp"

#include <condition_variable>
#include <deque>
#include <mutex>
#include <random>
#include <thread>

namespace canopy::detail {

struct JobPool::State {
  std::mutex mutex;
  std::condition_variable changed;
  std::deque<std::pair<std::string, std::function<void()>>> queue;
  std::vector<std::string> running;  // labels of jobs being run
  unsigned alive = 0;
  bool closing = false;
};

JobPool::JobPool(unsigned workers, std::chrono::nanoseconds jitter) : state_(std::make_shared<State>()) {
  state_->alive = workers;
  for (unsigned i = 0; i < workers; ++i) {
    // Each worker holds the state, so it may outlive a pool that gave up waiting.
    std::thread([state = state_, jitter] {
      // Wall-clock randomness on purpose: the jitter tests independence of thread timing.
      std::minstd_rand random(std::random_device{}());
      std::uniform_int_distribution<std::int64_t> sleep_ns(0, jitter.count());
      std::unique_lock lock(state->mutex);
      for (;;) {
        state->changed.wait(lock, [&] { return state->closing || !state->queue.empty(); });
        if (state->closing) break;
        auto [label, job] = std::move(state->queue.front());
        state->queue.pop_front();
        state->running.push_back(label);
        lock.unlock();
        if (jitter.count() > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(sleep_ns(random)));
        job();  // jobs catch their own exceptions (see ExecutorBase::submit_job)
        lock.lock();
        state->running.erase(std::find(state->running.begin(), state->running.end(), label));
      }
      --state->alive;
      state->changed.notify_all();
    }).detach();
  }
}

JobPool::~JobPool() {
  if (!shut_down_) shutdown(std::chrono::milliseconds(1000));
}

void JobPool::submit(std::string label, std::function<void()> job) {
  {
    const std::lock_guard lock(state_->mutex);
    state_->queue.emplace_back(std::move(label), std::move(job));
  }
  state_->changed.notify_one();
}

std::vector<std::string> JobPool::shutdown(std::chrono::milliseconds timeout) {
  shut_down_ = true;
  std::unique_lock lock(state_->mutex);
  state_->closing = true;
  state_->queue.clear();
  state_->changed.notify_all();
  state_->changed.wait_for(lock, timeout, [&] { return state_->alive == 0; });
  return state_->running;
}

}  // namespace canopy::detail
