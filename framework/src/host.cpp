#include "host.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <future>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "dds/bridge.hpp"
#include "log_output.hpp"

namespace canopy::detail {

namespace {

// stop() of every component, last first, each on a helper thread with a deadline.
void stop_components(BuiltGraph& graph, RunSummary& summary) {
  for (auto it = graph.components.rbegin(); it != graph.components.rend(); ++it) {
    ComponentRuntime* runtime = it->get();
    auto done = std::make_shared<std::promise<void>>();
    auto finished = done->get_future();
    std::thread([runtime, done] {
      runtime->stop();
      done->set_value();
    }).detach();
    if (finished.wait_for(graph.spec.stop_timeout) != std::future_status::ready) {
      summary.stuck.push_back(
          "instance '" + runtime->spec().name + "' (stop() did not return within " +
          std::to_string(
              std::chrono::duration_cast<std::chrono::milliseconds>(graph.spec.stop_timeout).count()) +
          " ms)");
    }
  }
}

}  // namespace

RunSummary run_graph(BuiltGraph& graph, StopControl& stop, const ExecutionLimits& limits, bool log_stats) {
  auto executor =
      graph.spec.executor == ExecutorKind::lockstep ? make_lockstep_executor() : make_threaded_executor();
  RunSummary summary;
  std::unique_ptr<DdsBridge> bridge;
  if (!graph.bridged_topics.empty()) {
    const bool reads_dds = std::any_of(graph.bridged_topics.begin(), graph.bridged_topics.end(),
                                       [](const BridgedTopic& t) { return t.incoming; });
    if (reads_dds && graph.spec.executor == ExecutorKind::lockstep) {
      write_log_line(
          LogLevel::warn, "host", std::nullopt,
          "this lockstep graph reads topics from DDS: they arrive in wall-clock order, so the run is "
          "not repeatable bit for bit");
    }
    bridge = std::make_unique<DdsBridge>(graph, graph.process);
    bridge->set_clock([&executor] { return executor->now(); });
  }
  const auto began = std::chrono::steady_clock::now();
  summary.began_at = executor->now();
  ExecutionReport report = executor->run(graph, stop, limits);
  summary.ended_at = executor->now();
  summary.stuck = std::move(report.stuck);
  if (summary.stuck.empty()) stop_components(graph, summary);
  if (bridge) summary.dds = bridge->stats();
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
  summary.ending = stop.ending();
  summary.reason = stop.reason();
  for (const auto& s : summary.stuck) {
    write_log_line(LogLevel::error, "host", std::nullopt, "did not stop in time: " + s);
  }
  if (log_stats && log_enabled(LogLevel::info)) {
    std::string dds;
    if (bridge) {
      for (const auto& row : summary.dds) {
        dds += "\n  dds " + std::string(row.outgoing ? "out " : "in  ") + row.topic + ": " +
               std::to_string(row.outgoing ? row.sent : row.received) +
               (row.outgoing ? " sent" : " received") +
               (row.rejected ? ", " + std::to_string(row.rejected) + " rejected" : "");
      }
    }
    write_log_line(LogLevel::info, "host", std::nullopt,
                   "graph '" + graph.spec.name + "' (process " + graph.process +
                       ") ended: " + summary.reason + "\n" + format_topic_stats(topic_stats(graph)) + dds +
                       "\n" + format_callback_times(callback_times(graph)));
  }
  return summary;
}

std::vector<TopicStatsRow> topic_stats(const BuiltGraph& graph) {
  std::vector<TopicStatsRow> rows;
  for (const Topic* topic : graph.bus->topics()) {
    TopicStatsRow row{topic->name(), topic->type(), topic->published(), topic->rate_hz(), {}};
    for (const auto& runtime : graph.components) {
      for (const auto& input : runtime->input_queues()) {
        if (input.queue->topic() == topic->name()) {
          row.subscribers.push_back({runtime->spec().name + "." + input.port, input.queue->stats()});
        }
      }
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string format_topic_stats(const std::vector<TopicStatsRow>& rows) {
  std::ostringstream out;
  out << std::left << std::setw(24) << "topic" << std::right << std::setw(10) << "published" << std::setw(10)
      << "rate_hz"
      << "  " << std::left << std::setw(24) << "subscriber" << std::right << std::setw(10) << "delivered"
      << std::setw(9) << "dropped" << std::setw(12) << "mean_lat_us" << std::setw(12) << "max_lat_us" << '\n';
  out << std::fixed << std::setprecision(1);
  for (const auto& row : rows) {
    auto head = [&] {
      out << std::left << std::setw(24) << row.topic << std::right << std::setw(10) << row.published
          << std::setw(10) << row.rate_hz << "  ";
    };
    if (row.subscribers.empty()) {
      head();
      out << "(no subscriber)\n";
    }
    for (const auto& s : row.subscribers) {
      head();
      const double mean =
          s.queue.delivered > 0 ? s.queue.latency_sum_us / static_cast<double>(s.queue.delivered) : 0.0;
      out << std::left << std::setw(24) << s.subscriber << std::right << std::setw(10) << s.queue.delivered
          << std::setw(9) << s.queue.dropped << std::setw(12) << mean << std::setw(12)
          << s.queue.latency_max_us << '\n';
    }
  }
  return out.str();
}

std::vector<InstanceCallbackTimes> callback_times(const BuiltGraph& graph) {
  std::vector<InstanceCallbackTimes> rows;
  for (const auto& runtime : graph.components) {
    rows.push_back({runtime->spec().name, runtime->spec().type, runtime->callback_times()});
  }
  return rows;
}

std::string format_callback_times(const std::vector<InstanceCallbackTimes>& rows) {
  std::ostringstream out;
  out << std::left << std::setw(16) << "instance" << std::setw(40) << "callback" << std::right
      << std::setw(10) << "count" << std::setw(11) << "mean_ms" << std::setw(11) << "p50_ms" << std::setw(11)
      << "max_ms" << std::setw(14) << "cpu_total_ms" << '\n';
  out << std::fixed << std::setprecision(3);
  for (const auto& instance : rows) {
    for (const auto& c : instance.callbacks) {
      out << std::left << std::setw(16) << instance.instance << std::setw(40) << c.callback << std::right
          << std::setw(10) << c.count << std::setw(11) << c.mean_ms << std::setw(11) << c.p50_ms
          << std::setw(11) << c.max_ms << std::setw(14);
      if (c.cpu_ms) {
        out << *c.cpu_ms << '\n';
      } else {
        out << "-" << '\n';
      }
    }
  }
  return out.str();
}

namespace {

std::string json_string(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\u%04x", c);
      out += escaped;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string json_value(const ParamValue& value) {
  std::ostringstream out;
  out << std::setprecision(17);
  auto one = [&](const auto& v) {
    using V = std::decay_t<decltype(v)>;
    if constexpr (std::is_same_v<V, std::string>) {
      out << json_string(v);
    } else if constexpr (std::is_same_v<V, bool>) {
      out << (v ? "true" : "false");
    } else {
      out << v;
    }
  };
  std::visit(
      [&](const auto& v) {
        using V = std::decay_t<decltype(v)>;
        if constexpr (requires { v.begin(); } && !std::is_same_v<V, std::string>) {
          out << '[';
          for (std::size_t i = 0; i < v.size(); ++i) {
            if (i) out << ',';
            one(v[i]);
          }
          out << ']';
        } else {
          one(v);
        }
      },
      value);
  return out.str();
}

std::uint64_t peak_rss_bytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<std::uint64_t>(usage.ru_maxrss) * 1024;  // Linux reports KiB
}

}  // namespace

void write_run_stats_json(const std::string& path, const BuiltGraph& graph, const RunSummary& summary) {
  std::ostringstream out;
  out << std::setprecision(10);
  out << "{\"graph\":" << json_string(graph.spec.name) << ",\"process\":" << json_string(graph.process)
      << ",\"reason\":" << json_string(summary.reason)
      << ",\"failed\":" << (summary.ending == Ending::failed ? "true" : "false")
      << ",\"graph_time_s\":" << std::chrono::duration<double>(summary.ended_at - summary.began_at).count()
      << ",\"wall_s\":" << summary.wall_s << ",\"peak_rss_bytes\":" << peak_rss_bytes() << ",\"instances\":[";
  bool first = true;
  for (const auto& runtime : graph.components) {
    out << (first ? "" : ",") << "{\"instance\":" << json_string(runtime->spec().name)
        << ",\"type\":" << json_string(runtime->spec().type) << ",\"params\":{";
    const auto& params = runtime->declared().params;
    for (std::size_t i = 0; i < params.size(); ++i) {
      out << (i ? "," : "") << json_string(params[i].spec.name) << ":" << json_value(params[i].value);
    }
    out << "}}";
    first = false;
  }
  out << "],\"callbacks\":[";
  first = true;
  for (const auto& instance : callback_times(graph)) {
    for (const auto& c : instance.callbacks) {
      out << (first ? "" : ",") << "{\"instance\":" << json_string(instance.instance)
          << ",\"type\":" << json_string(instance.type) << ",\"callback\":" << json_string(c.callback)
          << ",\"count\":" << c.count << ",\"mean_ms\":" << c.mean_ms << ",\"p50_ms\":" << c.p50_ms
          << ",\"max_ms\":" << c.max_ms << ",\"total_ms\":" << c.total_ms;
      if (c.cpu_ms) out << ",\"cpu_ms\":" << *c.cpu_ms;
      out << "}";
      first = false;
    }
  }
  out << "],\"topics\":[";
  first = true;
  for (const auto& topic : topic_stats(graph)) {
    out << (first ? "" : ",") << "{\"topic\":" << json_string(topic.topic)
        << ",\"type\":" << json_string(topic.type) << ",\"published\":" << topic.published
        << ",\"rate_hz\":" << topic.rate_hz << ",\"subscribers\":[";
    for (std::size_t i = 0; i < topic.subscribers.size(); ++i) {
      const auto& s = topic.subscribers[i];
      out << (i ? "," : "") << "{\"subscriber\":" << json_string(s.subscriber)
          << ",\"delivered\":" << s.queue.delivered << ",\"dropped\":" << s.queue.dropped << "}";
    }
    out << "]}";
    first = false;
  }
  out << "]}\n";
  std::ofstream file(path);
  file << out.str();
  if (!file.good())
    throw std::runtime_error("cannot write the run statistics to '" + path + "' (--stats-json)");
}

}  // namespace canopy::detail
