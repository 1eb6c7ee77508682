// Executors run a built graph until a stop is requested. `lockstep` runs every
// callback on one thread in a reproducible order and advances sim time only when
// the graph is idle (queues drained, background jobs done). `threaded` gives each
// component its own thread and runs timers against the system clock, or against
// sim time paced to the wall clock.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "graph_builder.hpp"
#include "stop_control.hpp"

namespace canopy::detail {

struct ExecutionLimits {
  std::optional<Duration> duration;  // of graph time (sim or system), from the start
};

struct ExecutionReport {
  std::vector<std::string> stuck;  // instances or jobs that did not finish in time
};

class Executor {
 public:
  virtual ~Executor() = default;
  // Starts the components, runs until `stop` is requested, and stops the loop.
  // Components' stop() is the caller's (see host.hpp).
  virtual ExecutionReport run(BuiltGraph& graph, StopControl& stop, const ExecutionLimits& limits) = 0;
  virtual Time now() const = 0;
};

// After the stop, on the calling thread (no component's own thread may run): what was
// published before the stop, and what that publishes in turn, is delivered — e.g. a
// mission's last status, sent with its stop request, reaches the recorder. No timer
// fires, no job is awaited; until `deadline`, in case callbacks keep publishing to each
// other.
void deliver_queued(BuiltGraph& graph, WallClock::time_point deadline);

std::unique_ptr<Executor> make_lockstep_executor();
std::unique_ptr<Executor> make_threaded_executor();

}  // namespace canopy::detail
