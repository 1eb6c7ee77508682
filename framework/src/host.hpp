// Runs a built graph to its end: executor loop, then every component's stop() with
// a deadline (a component that does not return is reported by name), then the
// per-topic statistics. The CLI's `run` and the tests use this.
#pragma once

#include <string>
#include <vector>

#include "callback_times.hpp"
#include "dds/bridge.hpp"
#include "executor.hpp"
#include "graph_builder.hpp"
#include "stop_control.hpp"

namespace canopy::detail {

struct RunSummary {
  Ending ending = Ending::finished;
  std::string reason;
  std::vector<std::string> stuck;  // not finished within stop_timeout: the process must not wait
  std::vector<BridgeStats> dds;    // per bridged topic
  Time began_at{};                 // graph time when the executor started (system clock: now)
  Time ended_at{};                 // graph time when the executor returned
  double wall_s = 0;               // wall-clock duration of the run
};

// `log_stats`: log the per-topic statistics table at the end (info level).
RunSummary run_graph(BuiltGraph& graph, StopControl& stop, const ExecutionLimits& limits = {},
                     bool log_stats = true);

struct SubscriberStats {
  std::string subscriber;  // "instance.port"
  QueueStats queue;
};
struct TopicStatsRow {
  std::string topic;
  std::string type;
  std::uint64_t published = 0;
  double rate_hz = 0;
  std::vector<SubscriberStats> subscribers;
};
std::vector<TopicStatsRow> topic_stats(const BuiltGraph& graph);
std::string format_topic_stats(const std::vector<TopicStatsRow>& rows);

struct InstanceCallbackTimes {
  std::string instance;
  std::string type;
  std::vector<CallbackTimeRow> callbacks;
};
std::vector<InstanceCallbackTimes> callback_times(const BuiltGraph& graph);
std::string format_callback_times(const std::vector<InstanceCallbackTimes>& rows);

// One JSON object: graph, process, reason, failed, graph time at the end, wall time,
// peak resident memory of this process, every instance's parameter values (defaults
// included), per-instance callback times and per-topic
// statistics — what evaluation scripts read after a run (`canopy run --stats-json`).
void write_run_stats_json(const std::string& path, const BuiltGraph& graph, const RunSummary& summary);

}  // namespace canopy::detail
