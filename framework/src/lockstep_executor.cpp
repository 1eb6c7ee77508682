// Lockstep: one thread runs every callback; the clock owner's step, then the graph
// drains (round-robin over components in graph order, oldest item first within a
// component), then background jobs are awaited and their completions delivered in
// submission order, then due timers fire, then sim time advances. Nothing depends on
// thread timing, so a seeded run is bit-for-bit repeatable. At the stop, the messages
// still queued are delivered before components stop.
#include <future>
#include <thread>

#include "executor.hpp"
#include "job_pool.hpp"
#include "log_output.hpp"
#include "timer_schedule.hpp"

namespace canopy::detail {

namespace {

struct PendingJob {
  ComponentRuntime* runtime;
  std::uint64_t generation;
  std::string name;
  std::future<std::function<void()>> completion;
};

class LockstepExecutor final : public Executor, private ExecutorHooks {
 public:
  ExecutionReport run(BuiltGraph& graph, StopControl& stop, const ExecutionLimits& limits) override {
    graph_ = &graph;
    stop_ = &stop;
    JobPool pool(std::max(1u, std::thread::hardware_concurrency()), graph.spec.job_jitter);
    pool_ = &pool;
    for (auto& runtime : graph.components) runtime->attach(this);
    for (auto& runtime : graph.components) timers_.schedule(*runtime, now_);
    for (auto& runtime : graph.components) {
      if (stop.requested()) break;
      runtime->start();
    }
    const double rtf = graph.spec.realtime_factor;
    const auto wall_start = WallClock::now();
    ComponentRuntime& owner = *graph.clock_owner;
    while (!stop.requested()) {
      const Time next = owner.step_clock(now_);
      drain();
      while (!stop.requested()) {
        TimerSchedule::Entry* timer = timers_.earliest(next);
        if (timer == nullptr) break;
        now_ = timer->due;
        timer->runtime->post_timer(timer->index, timer->generation, timer->name);
        timer->due = timer->due + timer->period;
        drain();
      }
      if (stop.requested()) break;
      now_ = next;
      if (limits.duration && now_ >= Time{} + *limits.duration) {
        stop.request("reached the run's duration limit", Ending::finished);
        break;
      }
      if (rtf > 0) {
        const auto wall_target =
            wall_start + std::chrono::duration_cast<WallClock::duration>(
                             std::chrono::duration<double, std::nano>(static_cast<double>(now_.ns) / rtf));
        const auto ahead = wall_target - WallClock::now();
        if (ahead > WallClock::duration::zero() && stop.wait_for(ahead)) break;
      }
    }
    deliver_queued(graph, WallClock::now() + graph.spec.stop_timeout);
    ExecutionReport report;
    jobs_.clear();
    for (auto& label :
         pool.shutdown(std::chrono::duration_cast<std::chrono::milliseconds>(graph.spec.stop_timeout))) {
      report.stuck.push_back("background job " + label);
    }
    pool_ = nullptr;
    return report;
  }

  Time now() const override { return now_; }

 private:
  // ExecutorHooks
  void submit_job(ComponentRuntime& runtime, std::uint64_t generation, std::string name,
                  ErasedJob job) override {
    auto promise = std::make_shared<std::promise<std::function<void()>>>();
    jobs_.push_back({&runtime, generation, name, promise->get_future()});
    pool_->submit(runtime.spec().name + "/" + name, [promise, job = std::move(job)] {
      try {
        promise->set_value(job());
      } catch (...) {
        promise->set_value([error = std::current_exception()] { std::rethrow_exception(error); });
      }
    });
  }
  void request_stop(std::string reason, bool failed) override {
    stop_->request(std::move(reason), failed ? Ending::failed : Ending::finished);
  }
  void wake(ComponentRuntime&) override {}
  void restarted(ComponentRuntime& runtime) override { timers_.schedule(runtime, now_); }

  // Runs callbacks until every queue is empty and no background job is pending.
  void drain() {
    while (!stop_->requested()) {
      bool progressed = false;
      for (auto& runtime : graph_->components) {
        if (runtime->run_one()) progressed = true;
      }
      if (progressed) continue;
      if (jobs_.empty()) return;
      deliver_job_completions();
    }
  }

  void deliver_job_completions() {
    auto jobs = std::move(jobs_);
    jobs_.clear();
    for (auto& job : jobs) {
      while (job.completion.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) {
        if (stop_->requested()) return;
      }
      job.runtime->post_job_completion(job.generation, job.name, job.completion.get());
    }
  }

  BuiltGraph* graph_ = nullptr;
  StopControl* stop_ = nullptr;
  JobPool* pool_ = nullptr;
  Time now_{};
  TimerSchedule timers_;
  std::vector<PendingJob> jobs_;
};

}  // namespace

std::unique_ptr<Executor> make_lockstep_executor() { return std::make_unique<LockstepExecutor>(); }

}  // namespace canopy::detail
