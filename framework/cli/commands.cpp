#include "commands.hpp"

#include <csignal>
#include <cstdlib>
#include <iostream>
#include <thread>

#include "graph_builder.hpp"
#include "host.hpp"
#include "plugin_loader.hpp"
#include "transport_bench.hpp"

namespace canopy::cli {

namespace {

const OptionSpec kHelp{"--help", false, false, "show this help"};
const OptionSpec kPluginPath{"--plugin-path", true, true,
                             "load plugins from DIR too (searched before CANOPY_PLUGIN_PATH)"};
const OptionSpec kSet{"--set", true, true, "override a parameter: INSTANCE.PARAM=VALUE (a YAML value)"};

bool wants_help(const ParsedArgs& args, const std::string& usage, const std::vector<OptionSpec>& options) {
  if (!args.has("--help")) return false;
  std::cout << "usage: " << usage << "\n\noptions:\n" << format_options(options);
  return true;
}

detail::ComponentRegistry load_registry(const ParsedArgs& args) {
  detail::ComponentRegistry registry;
  auto folders = args.all("--plugin-path");
  for (auto& folder : detail::default_plugin_path()) folders.push_back(folder);
  detail::load_plugins(folders, registry);
  return registry;
}

std::unique_ptr<detail::BuiltGraph> load_and_build(const ParsedArgs& args,
                                                   const detail::ComponentRegistry& registry) {
  if (args.positional.size() != 1) throw UsageError("expected exactly one GRAPH file");
  detail::LoadOptions options;
  detail::Diagnostics bad_overrides;
  for (const auto& text : args.all("--set")) {
    std::string why;
    if (auto o = detail::parse_param_override(text, &why)) {
      options.overrides.push_back(*o);
    } else {
      bad_overrides.error({"--set", 0, 0}, why);
    }
  }
  if (!bad_overrides.ok()) throw detail::ValidationError(bad_overrides);
  return detail::build_graph(detail::load_graph(args.positional[0], options), registry);
}

// Runs `body`, turning the framework's errors into messages and exit codes.
ExitCode guarded(const std::string& subject, const std::function<ExitCode()>& body) {
  try {
    return body();
  } catch (const UsageError& e) {
    std::cerr << "canopy: " << e.what() << " (see --help)\n";
    return ExitCode::usage;
  } catch (const detail::ValidationError& e) {
    const auto count = e.diagnostics().errors().size();
    std::cerr << e.what() << "canopy: " << subject << ": " << count << " error" << (count == 1 ? "" : "s")
              << ", nothing was run\n";
    return ExitCode::invalid_graph;
  } catch (const std::exception& e) {
    std::cerr << "canopy: " << subject << ": " << e.what() << '\n';
    return ExitCode::invalid_graph;
  }
}

std::atomic<int> g_signal{0};

// Blocks SIGINT/SIGTERM in every thread created after this call; one thread waits
// for them and requests the stop. A second signal ends the process at once.
void handle_stop_signals(detail::StopControl& stop) {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  std::thread([set, &stop] {
    for (;;) {
      int signal = 0;
      if (sigwait(&set, &signal) != 0) continue;
      if (g_signal.exchange(signal) != 0) std::_Exit(128 + signal);
      stop.request(std::string("received ") + (signal == SIGINT ? "SIGINT" : "SIGTERM"),
                   detail::Ending::signalled);
    }
  }).detach();
}

}  // namespace

const std::vector<Command>& commands() {
  static const std::vector<Command> all = {
      {"run", "run a graph in this process until it ends or Ctrl-C", run_command},
      {"check", "validate a graph (types, parameters, wiring) without running it", check_command},
      {"components", "list component types, or show one type's ports and parameters", components_command},
      {"graph", "print a graph's instances and topics (Graphviz with --dot)", graph_command},
      {"bench", "run a framework benchmark (transport) and print JSON lines", bench_command},
  };
  return all;
}

ExitCode run_command(const std::vector<std::string>& raw) {
  const std::vector<OptionSpec> options = {
      kSet, {"--duration", true, false, "stop after this many seconds of graph time"}, kPluginPath, kHelp};
  static detail::StopControl stop;  // outlives any thread the run leaves behind
  return guarded(raw.empty() ? "run" : raw.front(), [&] {
    const auto args = parse_args(raw, options);
    if (wants_help(args, "canopy run GRAPH [--set INSTANCE.PARAM=VALUE]... [--duration S]", options)) {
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
    auto graph = load_and_build(args, registry);
    const auto summary = detail::run_graph(*graph, stop, limits);
    ExitCode code = ExitCode::ok;
    if (summary.ending == detail::Ending::failed || !summary.stuck.empty()) code = ExitCode::runtime_failure;
    if (summary.ending == detail::Ending::signalled) code = static_cast<ExitCode>(128 + g_signal.load());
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
      {"--messages", true, false, "paced messages per latency case (default 2000)"}, kHelp};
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
    return ExitCode::ok;
  });
}

}  // namespace canopy::cli
