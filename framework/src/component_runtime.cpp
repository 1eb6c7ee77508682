#include "component_runtime.hpp"

#include <limits>
#include <stdexcept>

#include "log_output.hpp"

namespace canopy::detail {

ComponentRuntime::ComponentRuntime(ComponentSpec spec, const RegisteredType& type, ErrorPolicy policy,
                                   Bus& bus)
    : spec_(std::move(spec)), type_(type), policy_(policy), bus_(bus) {}

ComponentRuntime::~ComponentRuntime() {
  instance_.reset();  // before its Context
}

void ComponentRuntime::create_instance() {
  auto state = std::make_unique<ContextState>(spec_.name, spec_.type, spec_.params, spec_.owns_clock);
  context_ = std::make_unique<Context>(std::move(state));
  instance_ = type_.entry.create();
  if (!instance_) throw std::runtime_error("factory of type " + spec_.type + " returned null");
  instance_->configure(*context_);
  state_of(*context_).finish_configure(spec_.where);
}

void ComponentRuntime::configure() {
  try {
    create_instance();
  } catch (const std::exception& e) {
    if (!context_) throw;
    state_of(*context_).diagnostics.error(spec_.where, "instance '" + spec_.name + "' (type " + spec_.type +
                                                           ") failed to configure: " + e.what());
  }
}

void ComponentRuntime::bind_input(const std::string& port, Topic& topic, std::size_t depth,
                                  QueuePolicy policy, bool grow_when_full) {
  auto queue = std::make_unique<InputQueue>(topic.name(), depth, policy, grow_when_full);
  queue->set_notify([this] {
    if (hooks_ != nullptr) hooks_->wake(*this);
  });
  topic.attach(queue.get());
  inputs_.push_back({port, std::move(queue)});
  state_of(*context_).bound_inputs[port] = topic.name();
}

void ComponentRuntime::bind_output(const std::string& port, Topic& topic) {
  outputs_.emplace_back(port, &topic);
  rebind_outputs();
}

void ComponentRuntime::rebind_outputs() {
  for (auto& output : state_of(*context_).outputs) {
    for (const auto& [port, topic] : outputs_) {
      if (port == output.port) output.binding->bind(topic);
    }
  }
}

void ComponentRuntime::attach(ExecutorHooks* hooks) {
  hooks_ = hooks;
  state_of(*context_).services = this;
}

bool ComponentRuntime::start() {
  return instance_ && run_guarded("start()", std::nullopt, [this] { instance_->start(); });
}

bool ComponentRuntime::stop() {
  return !instance_ || run_guarded("stop()", std::nullopt, [this] { instance_->stop(); });
}

Time ComponentRuntime::now() const { return hooks_->now(); }

void ComponentRuntime::submit_job(std::string name, ErasedJob job) {
  auto timed = [times = times_, label = "background job '" + name + "' (worker)", job = std::move(job)] {
    const CallbackStopwatch stopwatch;
    auto continuation = job();
    stopwatch.record(*times, label);
    return continuation;
  };
  hooks_->submit_job(*this, generation_, std::move(name), std::move(timed));
}

void ComponentRuntime::request_stop(std::string reason, bool failed) {
  hooks_->request_stop(std::move(reason), failed);
}

void ComponentRuntime::record_stage_time(const std::string& stage, double seconds) {
  times_->record("stage '" + stage + "'", seconds);
}

void ComponentRuntime::post(std::string label, std::function<void()> task) {
  {
    const std::lock_guard lock(mutex_);
    tasks_.push_back({bus_.next_sequence(), std::move(label), std::move(task)});
  }
  if (hooks_ != nullptr) hooks_->wake(*this);
}

void ComponentRuntime::post_timer(std::size_t timer_index, std::uint64_t generation, const std::string& name,
                                  std::shared_ptr<std::atomic<bool>> pending) {
  post("timer '" + name + "'", [this, timer_index, generation, pending = std::move(pending)] {
    if (pending) pending->store(false);
    if (generation != generation_) return;  // declared by an instance since restarted
    state_of(*context_).timers.at(timer_index).callback();
  });
}

void ComponentRuntime::post_job_completion(std::uint64_t generation, const std::string& name,
                                           std::function<void()> done) {
  post("background job '" + name + "'", [this, generation, done = std::move(done)] {
    if (generation == generation_ && done) done();
  });
}

bool ComponentRuntime::run_one() {
  // The oldest item by bus sequence, among the input queues and the task queue.
  std::uint64_t best = std::numeric_limits<std::uint64_t>::max();
  BoundInput* best_input = nullptr;
  for (auto& input : inputs_) {
    const auto sequence = input.queue->front_sequence();
    if (sequence < best) {
      best = sequence;
      best_input = &input;
    }
  }
  std::optional<Task> task;
  {
    const std::lock_guard lock(mutex_);
    if (!tasks_.empty() && tasks_.front().sequence < best) {
      task = std::move(tasks_.front());
      tasks_.pop_front();
    }
  }
  if (task) {
    run_guarded(task->label, std::nullopt, task->run);
    return true;
  }
  if (best_input == nullptr) return false;
  Envelope envelope;
  if (!best_input->queue->pop(envelope)) return false;
  best_input->queue->record_latency(
      std::chrono::duration<double, std::micro>(WallClock::now() - envelope.published_wall).count());
  const auto& declared_inputs = state_of(*context_).inputs;
  const auto it = std::find_if(declared_inputs.begin(), declared_inputs.end(),
                               [&](const InputDeclaration& d) { return d.port == best_input->port; });
  if (it == declared_inputs.end()) return true;  // a restarted instance no longer declares it
  run_guarded("input '" + best_input->port + "'", envelope, [&] { it->callback(envelope.message); });
  return true;
}

void ComponentRuntime::wait_for_work(const std::function<bool()>& stop_waiting) {
  std::unique_lock lock(mutex_);
  work_.wait(lock, [&] {
    if (stop_waiting() || !tasks_.empty()) return true;
    for (const auto& input : inputs_) {
      if (input.queue->front_sequence() != std::numeric_limits<std::uint64_t>::max()) return true;
    }
    return false;
  });
}

void ComponentRuntime::wake_waiter() {
  { const std::lock_guard lock(mutex_); }  // orders the wake after a waiter's check
  work_.notify_all();
}

Time ComponentRuntime::step_clock(Time now) {
  Time next = now + last_clock_step_;
  run_guarded("clock step", std::nullopt, [&] {
    const Time wanted = state_of(*context_).clock_step(now);
    if (wanted <= now) {
      throw std::runtime_error("clock step returned " + to_string(wanted) +
                               ", which is not after the current time " + to_string(now));
    }
    next = wanted;
  });
  last_clock_step_ = next - now;
  return next;
}

void ComponentRuntime::stop_blocking_publishers() {
  for (auto& input : inputs_) input.queue->stop_blocking();
}

void ComponentRuntime::close_queues() {
  for (auto& input : inputs_) input.queue->close();
}

std::vector<InputQueueInfo> ComponentRuntime::input_queues() const {
  std::vector<InputQueueInfo> out;
  for (const auto& input : inputs_) out.push_back({input.port, input.queue.get()});
  return out;
}

bool ComponentRuntime::run_guarded(const std::string& where, const std::optional<Envelope>& envelope,
                                   const std::function<void()>& body) {
  std::string what;
  try {
    const CallbackStopwatch stopwatch;
    body();
    stopwatch.record(*times_, where);
    return true;
  } catch (const std::exception& e) {
    what = e.what();
  } catch (...) {
    what = "an exception not derived from std::exception";
  }
  ++failures_;
  std::string message = "instance '" + spec_.name + "' (type " + spec_.type + ") threw in " + where;
  if (envelope) {
    message += " on the message published at " + to_string(envelope->published_at);
    const auto& inputs = state_of(*context_).inputs;
    for (const auto& input : inputs) {
      if (input.stamp == nullptr || where != "input '" + input.port + "'") continue;
      if (const auto stamp = input.stamp(envelope->message.get())) {
        message += " (stamp " + to_string(*stamp) + ")";
      }
    }
  }
  message += ": " + what + " [on_error: " + std::string(to_string(policy_)) + "]";
  write_log_line(LogLevel::error, spec_.name, hooks_ ? std::optional<Time>(hooks_->now()) : std::nullopt,
                 message);
  apply_failure_policy(where);
  return false;
}

void ComponentRuntime::apply_failure_policy(const std::string& where) {
  switch (policy_) {
    case ErrorPolicy::ignore:
      return;
    case ErrorPolicy::stop:
      if (hooks_ != nullptr) hooks_->request_stop("instance '" + spec_.name + "' failed in " + where, true);
      return;
    case ErrorPolicy::restart:
      if (where == "stop()") return;  // it is going away anyway
      restart();
      return;
  }
}

void ComponentRuntime::restart() {
  write_log_line(LogLevel::warn, spec_.name, hooks_->now(), "restarting from its configuration");
  try {
    instance_->stop();
  } catch (...) {
    // A failing instance may fail to stop too; it is replaced either way.
  }
  instance_.reset();
  ++generation_;
  try {
    create_instance();
    rebind_outputs();
    for (const auto& input : inputs_) state_of(*context_).bound_inputs[input.port] = input.queue->topic();
    state_of(*context_).services = this;
    hooks_->restarted(*this);
    instance_->start();
  } catch (const std::exception& e) {
    write_log_line(LogLevel::error, spec_.name, hooks_->now(),
                   std::string("restart failed: ") + e.what() + "; stopping the graph");
    hooks_->request_stop("instance '" + spec_.name + "' could not be restarted", true);
  }
}

}  // namespace canopy::detail
