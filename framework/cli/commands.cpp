#include "commands.hpp"

#include <csignal>
#include <cstdlib>
#include <iostream>
#include <thread>

#include "cli_common.hpp"
#include "dds_transport_bench.hpp"
#include "graph_builder.hpp"
#include "host.hpp"
#include "signals.hpp"
#include "transport_bench.hpp"

namespace canopy::cli {

const std::vector<Command>& commands() {
  static const std::vector<Command> all = {
      {"run", "run a graph (or one process of it) in this process until it ends or Ctrl-C", run_command},
      {"launch", "run a graph as one process per `process:` value, connected over DDS", launch_command},
      {"topic", "list, echo, measure or publish DDS topics (like ros2 topic)", topic_command},
      {"check", "validate a graph (types, parameters, wiring) without running it", check_command},
      {"components", "list component types, or show one type's ports and parameters", components_command},
      {"graph", "print a graph's instances and topics (Graphviz with --dot)", graph_command},
      {"bench", "run a framework benchmark (transport) and print JSON lines", bench_command},
  };
  return all;
}

ExitCode run_command(const std::vector<std::string>& raw) {
  const std::vector<OptionSpec> options = {
      kSet,
      {"--duration", true, false, "stop after this many seconds of graph time"},
      {"--process", true, false, "run only this process's components"},
      {"--stats-json", true, false, "write the run's statistics (times, memory, callbacks, topics) to FILE"},
      kPluginPath,
      kHelp};
  static detail::StopControl stop;  // outlives any thread the run leaves behind
  return guarded(raw.empty() ? "run" : raw.front(), [&] {
    const auto args = parse_args(raw, options);
    if (wants_help(args,
                   "canopy run GRAPH [--set INSTANCE.PARAM=VALUE]... [--duration S] [--process NAME] "
                   "[--stats-json FILE]",
                   options)) {
      return ExitCode::ok;
    }
    detail::ExecutionLimits limits;
    if (const auto d = args.value("--duration")) {
      char* end = nullptr;
      const double seconds = std::strtod(d->c_str(), &end);
      if (end == d->c_str() || *end != '\0' || !(seconds > 0)) {
        throw UsageError("--duration expects seconds > 0, got '" + *d + "'");
      }
      limits.duration = seconds_to_duration(seconds);
    }
    handle_stop_signals(stop);
    const auto registry = load_registry(args);
    auto graph = load_and_build(args, registry, detail::BuildOptions{args.value("--process")});
    const auto summary = detail::run_graph(*graph, stop, limits);
    if (const auto path = args.value("--stats-json")) detail::write_run_stats_json(*path, *graph, summary);
    ExitCode code = ExitCode::ok;
    if (summary.ending == detail::Ending::failed || !summary.stuck.empty()) code = ExitCode::runtime_failure;
    if (summary.ending == detail::Ending::signalled) code = static_cast<ExitCode>(128 + received_signal());
    if (!summary.stuck.empty()) {
      // Threads are still inside component code: do not run destructors under them.
      std::cerr.flush();
      std::_Exit(static_cast<int>(code));
    }
    return code;
  });
}

ExitCode check_command(const std::vector<std::string>& raw) {
  const std::vector<OptionSpec> options = {kSet, kPluginPath, kHelp};
  return guarded(raw.empty() ? "check" : raw.front(), [&] {
    const auto args = parse_args(raw, options);
    if (wants_help(args, "canopy check GRAPH [--set INSTANCE.PARAM=VALUE]...", options)) return ExitCode::ok;
    const auto registry = load_registry(args);
    const auto graph = load_and_build(args, registry);
    std::cout << args.positional[0] << ": ok (" << graph->components.size() << " components, "
              << graph->bus->topics().size() << " topics)\n";
    return ExitCode::ok;
  });
}

ExitCode graph_command(const std::vector<std::string>& raw) {
  const std::vector<OptionSpec> options = {
      {"--dot", false, false, "print Graphviz (the default output)"}, kSet, kPluginPath, kHelp};
  return guarded(raw.empty() ? "graph" : raw.front(), [&] {
    const auto args = parse_args(raw, options);
    if (wants_help(args, "canopy graph GRAPH --dot   (e.g. | dot -Tsvg > graph.svg)", options)) {
      return ExitCode::ok;
    }
    const auto registry = load_registry(args);
    const auto graph = load_and_build(args, registry);
    std::cout << "digraph \"" << graph->spec.name << "\" {\n  rankdir=LR;\n";
    for (const auto* topic : graph->bus->topics()) {
      std::cout << "  \"" << topic->name() << "\" [shape=ellipse, label=\"" << topic->name() << "\\n"
                << topic->type() << "\"];\n";
    }
    for (const auto& runtime : graph->components) {
      const auto& spec = runtime->spec();
      std::cout << "  \"" << spec.name << "\" [shape=box, style=rounded, label=\"" << spec.name << "\\n"
                << spec.type << (spec.owns_clock ? "\\n(owns clock)" : "") << "\"];\n";
      for (const auto& out : spec.outputs) {
        std::cout << "  \"" << spec.name << "\" -> \"" << out.topic << "\" [label=\"" << out.port << "\"];\n";
      }
      for (const auto& in : spec.inputs) {
        std::cout << "  \"" << in.topic << "\" -> \"" << spec.name << "\" [label=\"" << in.port << "\"];\n";
      }
    }
    std::cout << "}\n";
    return ExitCode::ok;
  });
}

ExitCode bench_command(const std::vector<std::string>& raw) {
  const std::vector<OptionSpec> options = {
      {"--messages", true, false, "paced messages per latency case (default 2000 in-process, 500 DDS)"},
      kHelp};
  return guarded("bench", [&] {
    const auto args = parse_args(raw, options);
    if (wants_help(args, "canopy bench transport [--messages N]", options)) return ExitCode::ok;
    if (args.positional.size() != 1 || args.positional[0] != "transport") {
      throw UsageError("expected a benchmark name; available: transport");
    }
    detail::TransportBenchOptions bench;
    if (const auto n = args.value("--messages")) {
      bench.latency_messages = std::max(10, std::atoi(n->c_str()));
    }
    detail::run_transport_bench(bench, std::cout);
    detail::DdsTransportBenchOptions dds_bench;
    if (args.has("--messages")) {
      dds_bench.latency_messages = bench.latency_messages;
      dds_bench.throughput_messages = std::min(200, bench.latency_messages);
    }
    detail::run_dds_transport_bench(dds_bench, std::cout);
    return ExitCode::ok;
  });
}

}  // namespace canopy::cli
