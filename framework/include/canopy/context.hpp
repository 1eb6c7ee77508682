// A component's window on the framework. Everything a component needs is declared
// through its Context in Component::configure: parameters (with schema), input and
// output ports, timers, clock ownership. After configure the Context stays valid
// for the component's whole life: use it for now(), log(), background jobs and
// request_stop(). The framework owns the Context; it outlives the component.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>

#include "canopy/logger.hpp"
#include "canopy/message.hpp"
#include "canopy/params.hpp"
#include "canopy/ports.hpp"
#include "canopy/time.hpp"

namespace canopy {

class Context;

namespace detail {
class ContextState;
// The framework's side of a Context (declared with ContextState, internal).
ContextState& state_of(Context& context);
using ErasedCallback = std::function<void(const std::shared_ptr<const void>&)>;
using ErasedStamp = std::optional<Time> (*)(const void*);
// A background job returns the continuation to run on the component's own thread.
using ErasedJob = std::function<std::function<void()>()>;
}  // namespace detail

// Measures one stage of a component's work (wall time from construction to
// destruction); it appears as "stage 'NAME'" beside the callbacks in the run's timing
// table and `canopy run --stats-json`. Make it with Context::time_stage.
class StageTimer {
 public:
  StageTimer(const StageTimer&) = delete;
  StageTimer& operator=(const StageTimer&) = delete;
  ~StageTimer();

 private:
  friend class Context;
  StageTimer(Context& context, std::string_view stage);
  Context& context_;
  std::string stage_;
  std::chrono::steady_clock::time_point began_;
};

class Context {
 public:
  explicit Context(std::unique_ptr<detail::ContextState> state);
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  // --- declarations (configure only) ------------------------------------------

  // Declares a parameter and returns the graph's value (validated) or the default.
  template <class T>
  T param(std::string_view name, const T& default_value, std::string_view description, Bounds bounds = {}) {
    ParamSpec spec{std::string(name), detail::param_type_for<T>(), detail::to_param_value(default_value),
                   std::string(description), detail::implied_bounds<T>(std::move(bounds))};
    return detail::from_param_value<T>(declare_param(std::move(spec)));
  }
  // Declares every field that `options` lists (visit_fields, see canopy/fields.hpp) as
  // the parameter `prefix` + its name, defaulting to the field's value, and sets the
  // fields to the graph's values.
  template <class Options>
  void params(Options& options, std::string_view prefix = {}) {
    params_of([&](auto&& visit) { options.visit_fields(visit); }, prefix);
  }
  // The same for a subset: `visit_fields(visit)` calls visit(field(…)) for each field,
  // e.g. [&](auto&& visit) { options.visit_drift_fields(visit); }.
  template <class VisitFields>
  void params_of(VisitFields&& visit_fields, std::string_view prefix = {}) {
    visit_fields([&](auto field) {
      field.value = param(std::string(prefix) + std::string(field.name), field.value, field.help,
                          std::move(field.bounds));
    });
  }
  // String literals declare text parameters.
  std::string param(std::string_view name, const char* default_value, std::string_view description,
                    Bounds bounds = {}) {
    return param<std::string>(name, std::string(default_value), description, std::move(bounds));
  }

  template <class T>
  Publisher<T> publisher(std::string_view port, std::string_view description = {}) {
    return Publisher<T>(declare_output(port, MessageTraits<T>::name(), description));
  }

  // `callback` takes `const std::shared_ptr<const T>&` (to keep the message) or `const T&`.
  template <class T, class Callback>
  void subscribe(std::string_view port, Callback callback, SubscribeOptions options = {}) {
    detail::ErasedCallback erased;
    if constexpr (std::is_invocable_v<Callback&, const std::shared_ptr<const T>&>) {
      erased = [cb = std::move(callback)](const std::shared_ptr<const void>& m) mutable {
        cb(std::static_pointer_cast<const T>(m));
      };
    } else {
      static_assert(std::is_invocable_v<Callback&, const T&>,
                    "subscribe callback must take const std::shared_ptr<const T>& or const T&");
      erased = [cb = std::move(callback)](const std::shared_ptr<const void>& m) mutable {
        cb(*static_cast<const T*>(m.get()));
      };
    }
    declare_input(port, MessageTraits<T>::name(), std::move(options), std::move(erased),
                  [](const void* m) { return message_stamp(*static_cast<const T*>(m)); });
  }

  // Calls `callback` every `period` of graph time, first at now() + period.
  void timer(std::string_view name, Duration period, std::function<void()> callback);

  // True when the graph binds input `port` to a topic (known from start() on; optional
  // inputs may be left unbound).
  bool input_bound(std::string_view port) const;
  // The topic bound to input `port` ("" when unbound), for messages that name it.
  std::string input_topic(std::string_view port) const;

  // True when the graph marks this instance `owns_clock: true`.
  bool owns_clock() const;
  // The clock owner's step: called with the current sim time, returns the time of
  // its next step (> now). In lockstep, time advances only after every queue has
  // drained and every background job has finished. Only for the clock owner.
  void drive_clock(std::function<Time(Time now)> step);

  // --- services (any time after configure) -------------------------------------

  Time now() const;
  const Logger& log() const;
  const std::string& instance_name() const;
  const std::string& type_name() const;

  // Runs `work` on a worker thread, then `done(result)` on this component's own
  // thread (callbacks of a component never overlap). With the lockstep executor
  // the clock waits for the job and `done` runs at a deterministic point.
  template <class Work, class Done>
  void run_in_background(std::string_view name, Work work, Done done) {
    using Result = std::invoke_result_t<Work&>;
    if constexpr (std::is_void_v<Result>) {
      submit_job(name, [work = std::move(work), done = std::move(done)]() mutable -> std::function<void()> {
        work();
        return [done]() mutable { done(); };
      });
    } else {
      submit_job(name, [work = std::move(work), done = std::move(done)]() mutable -> std::function<void()> {
        auto result = std::make_shared<Result>(work());
        return [done, result]() mutable { done(std::move(*result)); };
      });
    }
  }

  // Ends the whole graph run (e.g. a mission finished). `failed` makes the run's
  // exit status a runtime failure.
  void request_stop(std::string_view reason, bool failed = false);

  // Times the enclosing scope as stage `stage`: `auto timer = ctx.time_stage("integration");`.
  [[nodiscard]] StageTimer time_stage(std::string_view stage) { return StageTimer(*this, stage); }
  // Records one duration of stage `stage` that the component measured itself (e.g. the
  // parts of one call into its core).
  void record_stage_time(const std::string& stage, double seconds);

 private:
  friend detail::ContextState& detail::state_of(Context& context);

  ParamValue declare_param(ParamSpec spec);
  detail::OutputPort* declare_output(std::string_view port, std::string type, std::string_view description);
  void declare_input(std::string_view port, std::string type, SubscribeOptions options,
                     detail::ErasedCallback callback, detail::ErasedStamp stamp);
  void submit_job(std::string_view name, detail::ErasedJob job);

  std::unique_ptr<detail::ContextState> state_;
};

}  // namespace canopy
