// One component instance as the executors run it: the instance and its Context,
// its input queues (which outlive restarts), its pending tasks (timer firings, job
// completions, clock steps), and the failure policy applied when a callback throws.
// run_one() executes the oldest pending item, so a component with several inputs
// sees messages in publication order, and its callbacks never overlap.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "callback_times.hpp"
#include "canopy/component.hpp"
#include "context_state.hpp"
#include "graph_spec.hpp"
#include "registry.hpp"
#include "topic.hpp"

namespace canopy::detail {

class ComponentRuntime;

// What a runtime needs from the executor running it.
class ExecutorHooks {
 public:
  virtual ~ExecutorHooks() = default;
  virtual Time now() const = 0;
  virtual void submit_job(ComponentRuntime& runtime, std::uint64_t generation, std::string name,
                          ErasedJob job) = 0;
  virtual void request_stop(std::string reason, bool failed) = 0;
  virtual void wake(ComponentRuntime& runtime) = 0;
  virtual void restarted(ComponentRuntime& runtime) = 0;
};

struct InputQueueInfo {
  std::string port;
  const InputQueue* queue;
};

class ComponentRuntime : private ContextServices {
 public:
  ComponentRuntime(ComponentSpec spec, const RegisteredType& type, ErrorPolicy policy, Bus& bus);
  ~ComponentRuntime() override;

  // Creates and configures the instance; problems land in diagnostics().
  void configure();
  const ContextState& declared() const { return state_of(*context_); }
  const Diagnostics& diagnostics() const { return state_of(*context_).diagnostics; }
  const ComponentSpec& spec() const { return spec_; }

  // Wiring, after configure (the graph builder has checked names and types).
  void bind_input(const std::string& port, Topic& topic, std::size_t depth, QueuePolicy policy,
                  bool grow_when_full);
  void bind_output(const std::string& port, Topic& topic);

  // Lifecycle, driven by an executor. Returns false when the callback threw.
  void attach(ExecutorHooks* hooks);
  bool start();
  bool stop();

  // Dispatch.
  void post(std::string label, std::function<void()> task);
  // `pending`, when given, is cleared as the firing runs (lets an executor skip
  // firings a slow component has not yet caught up with).
  // `name` is the executor's copy (the Context may be replaced by a restart meanwhile).
  void post_timer(std::size_t timer_index, std::uint64_t generation, const std::string& name,
                  std::shared_ptr<std::atomic<bool>> pending = nullptr);
  void post_job_completion(std::uint64_t generation, const std::string& name, std::function<void()> done);
  bool run_one();
  // Waits (threaded executor) until there is work or `stop_waiting()` holds.
  void wait_for_work(const std::function<bool()>& stop_waiting);
  void wake_waiter();
  // The clock owner's step; applies the failure policy when it throws.
  Time step_clock(Time now);
  // At the stop (threaded executor): publishers into these queues no longer block.
  void stop_blocking_publishers();
  void close_queues();

  std::uint64_t generation() const { return generation_; }
  std::vector<InputQueueInfo> input_queues() const;
  std::uint64_t failures() const { return failures_; }
  // Wall-clock durations of this instance's callbacks and background jobs.
  std::vector<CallbackTimeRow> callback_times() const { return times_->rows(); }

 private:
  struct Task {
    std::uint64_t sequence;
    std::string label;
    std::function<void()> run;
  };
  struct BoundInput {
    std::string port;
    std::unique_ptr<InputQueue> queue;
  };

  // ContextServices
  Time now() const override;
  void submit_job(std::string name, ErasedJob job) override;
  void request_stop(std::string reason, bool failed) override;
  void record_stage_time(const std::string& stage, double seconds) override;

  void create_instance();
  void rebind_outputs();
  bool run_guarded(const std::string& where, const std::optional<Envelope>& envelope,
                   const std::function<void()>& body);
  void apply_failure_policy(const std::string& where);
  void restart();

  ComponentSpec spec_;
  const RegisteredType& type_;
  const ErrorPolicy policy_;
  Bus& bus_;
  ExecutorHooks* hooks_ = nullptr;
  std::unique_ptr<Context> context_;
  std::unique_ptr<Component> instance_;
  std::vector<BoundInput> inputs_;
  std::vector<std::pair<std::string, Topic*>> outputs_;
  std::uint64_t generation_ = 0;
  std::uint64_t failures_ = 0;
  Duration last_clock_step_{std::chrono::milliseconds(1)};
  std::shared_ptr<CallbackTimes> times_ = std::make_shared<CallbackTimes>();  // jobs may outlive a restart

  mutable std::mutex mutex_;  // guards tasks_ and waiting
  std::condition_variable work_;
  std::deque<Task> tasks_;
};

}  // namespace canopy::detail
