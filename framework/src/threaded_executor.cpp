// Threaded: each component runs on its own thread (its callbacks stay serialised),
// one thread fires timers, and with clock: sim one thread steps the clock owner,
// pacing sim time to realtime_factor × wall time. Slow components lose timer
// firings and, with drop_oldest queues, messages — as on a real vehicle. At the stop,
// the messages still queued are delivered before components stop.
#include <atomic>
#include <future>
#include <thread>

#include "executor.hpp"
#include "job_pool.hpp"
#include "log_output.hpp"
#include "timer_schedule.hpp"

namespace canopy::detail {

namespace {

class ThreadedExecutor final : public Executor, private ExecutorHooks {
 public:
  ExecutionReport run(BuiltGraph& graph, StopControl& stop, const ExecutionLimits& limits) override {
    graph_ = &graph;
    stop_ = &stop;
    sim_ = graph.spec.clock == ClockKind::sim;
    JobPool pool(std::max(1u, std::thread::hardware_concurrency()), graph.spec.job_jitter);
    pool_ = &pool;
    for (auto& runtime : graph.components) runtime->attach(this);
    {
      const std::lock_guard lock(timer_mutex_);
      for (auto& runtime : graph.components) timers_.schedule(*runtime, now());
    }
    for (auto& runtime : graph.components) {
      if (stop.requested()) break;
      runtime->start();
    }

    std::vector<std::pair<std::string, std::future<void>>> threads;
    auto spawn = [&](std::string name, std::function<void()> body) {
      auto done = std::make_shared<std::promise<void>>();
      threads.emplace_back(std::move(name), done->get_future());
      std::thread([body = std::move(body), done] {
        body();
        done->set_value();
      }).detach();
    };
    for (auto& runtime : graph.components) {
      ComponentRuntime* rt = runtime.get();
      spawn("instance '" + rt->spec().name + "'", [this, rt] {
        while (!stop_->requested()) {
          rt->wait_for_work([this] { return stop_->requested(); });
          if (stop_->requested()) break;
          rt->run_one();
        }
      });
    }
    spawn("the timer thread", [this] { fire_timers(); });
    if (sim_) spawn("the clock driver", [this, limits] { drive_clock(limits); });

    if (!sim_ && limits.duration) {
      if (!stop.wait_for(*limits.duration)) {
        request_stop("reached the run's duration limit", false);
      }
    }
    stop.wait();

    // Release everything that may wait: components, blocked publishers, timers.
    for (auto& runtime : graph.components) {
      runtime->stop_blocking_publishers();
      runtime->wake_waiter();
    }
    notify_clock_changed();
    const auto timeout = graph.spec.stop_timeout;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    ExecutionReport report;
    for (auto& [name, done] : threads) {
      if (done.wait_until(deadline) != std::future_status::ready) {
        report.stuck.push_back(name + " (still in a callback)");
      }
    }
    if (report.stuck.empty()) deliver_queued(graph, deadline);  // every component thread has ended
    for (auto& runtime : graph.components) runtime->close_queues();
    for (auto& label : pool.shutdown(std::chrono::duration_cast<std::chrono::milliseconds>(timeout))) {
      report.stuck.push_back("background job " + label);
    }
    pool_ = nullptr;
    return report;
  }

  Time now() const override {
    if (sim_) return Time{sim_now_.load()};
    return Time{
        std::chrono::duration_cast<Duration>(std::chrono::system_clock::now().time_since_epoch()).count()};
  }

 private:
  void submit_job(ComponentRuntime& runtime, std::uint64_t generation, std::string name,
                  ErasedJob job) override {
    pool_->submit(runtime.spec().name + "/" + name, [&runtime, generation, name, job = std::move(job)] {
      std::function<void()> done;
      try {
        done = job();
      } catch (...) {
        done = [error = std::current_exception()] { std::rethrow_exception(error); };
      }
      runtime.post_job_completion(generation, name, std::move(done));
    });
  }
  void request_stop(std::string reason, bool failed) override {
    stop_->request(std::move(reason), failed ? Ending::failed : Ending::finished);
    notify_clock_changed();
  }
  // Taking the lock first means a timer thread between its checks and its wait
  // cannot miss the notification.
  void notify_clock_changed() {
    { const std::lock_guard lock(timer_mutex_); }
    clock_changed_.notify_all();
  }
  void wake(ComponentRuntime& runtime) override { runtime.wake_waiter(); }
  void restarted(ComponentRuntime& runtime) override {
    {
      const std::lock_guard lock(timer_mutex_);
      timers_.schedule(runtime, now());
    }
    notify_clock_changed();
  }

  void fire_timers() {
    std::unique_lock lock(timer_mutex_);
    while (!stop_->requested()) {
      TimerSchedule::Entry* best = timers_.earliest();
      if (best == nullptr) {
        clock_changed_.wait(lock, [&] { return stop_->requested() || !timers_.empty(); });
        continue;
      }
      const Time due = best->due;
      if (now() < due) {
        if (sim_) {
          clock_changed_.wait(lock);  // the clock driver or a restart wakes us
        } else {
          clock_changed_.wait_for(lock, due - now());
        }
        continue;
      }
      // A component still busy with its previous firing skips this one.
      if (!best->pending->exchange(true)) {
        best->runtime->post_timer(best->index, best->generation, best->name, best->pending);
      }
      best->due = best->due + best->period;
      if (best->due <= now()) best->due = now() + best->period;  // no burst after a stall
    }
  }

  void drive_clock(ExecutionLimits limits) {
    ComponentRuntime& owner = *graph_->clock_owner;
    const double rtf = graph_->spec.realtime_factor;
    const auto wall_start = WallClock::now();
    Time t = now();
    while (!stop_->requested()) {
      auto next = std::make_shared<std::promise<Time>>();
      auto next_time = next->get_future();
      owner.post("clock step", [&owner, t, next] { next->set_value(owner.step_clock(t)); });
      while (next_time.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) {
        if (stop_->requested()) return;
      }
      t = next_time.get();
      const auto wall_target =
          wall_start + std::chrono::duration_cast<WallClock::duration>(
                           std::chrono::duration<double, std::nano>(static_cast<double>(t.ns) / rtf));
      const auto ahead = wall_target - WallClock::now();
      if (ahead > WallClock::duration::zero() && stop_->wait_for(ahead)) return;
      {
        const std::lock_guard lock(timer_mutex_);
        sim_now_.store(t.ns);
      }
      clock_changed_.notify_all();  // sim_now_ was stored under the lock
      if (limits.duration && t >= Time{} + *limits.duration) {
        request_stop("reached the run's duration limit", false);
      }
    }
  }

  BuiltGraph* graph_ = nullptr;
  StopControl* stop_ = nullptr;
  JobPool* pool_ = nullptr;
  bool sim_ = false;
  std::atomic<std::int64_t> sim_now_{0};
  std::mutex timer_mutex_;
  std::condition_variable clock_changed_;
  TimerSchedule timers_;
};

}  // namespace

std::unique_ptr<Executor> make_threaded_executor() { return std::make_unique<ThreadedExecutor>(); }

}  // namespace canopy::detail
