// A graph as written in YAML, after includes, params files and --set overrides are
// resolved, with the source location of everything a later check may complain about.
#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "canopy/ports.hpp"
#include "canopy/time.hpp"
#include "context_state.hpp"
#include "dds/dds_settings.hpp"
#include "diagnostics.hpp"

namespace canopy::detail {

enum class ClockKind { system, sim };
enum class ExecutorKind { threaded, lockstep };
enum class ErrorPolicy { stop, restart, ignore };

std::string_view to_string(ClockKind kind);
std::string_view to_string(ExecutorKind kind);
std::string_view to_string(ErrorPolicy policy);

struct InputBinding {
  std::string port;
  std::string topic;
  std::optional<std::size_t> queue_depth;  // overrides the component's default
  std::optional<QueuePolicy> policy;
  SourceLocation where;
};

struct OutputBinding {
  std::string port;
  std::string topic;
  SourceLocation where;
};

struct ComponentSpec {
  std::string name;
  std::string type;
  SourceLocation where;                         // the instance's key
  SourceLocation type_where;                    // its `type:` value
  std::map<std::string, ProvidedParam> params;  // dotted names, files then inline then --set
  std::vector<InputBinding> inputs;
  std::vector<OutputBinding> outputs;
  std::string process;  // empty = the default process
  bool owns_clock = false;
};

struct GraphSpec {
  std::string name;
  std::string file;
  ClockKind clock = ClockKind::system;
  ExecutorKind executor = ExecutorKind::threaded;
  double realtime_factor = 1.0;  // sim seconds per wall second; 0 = as fast as possible
  ErrorPolicy on_error = ErrorPolicy::stop;
  Duration stop_timeout = std::chrono::milliseconds(500);
  // Each background job first sleeps a random wall time up to this: a test that a run does
  // not depend on how long its jobs take (0: off).
  Duration job_jitter{};
  SourceLocation clock_where;
  SourceLocation executor_where;
  DdsSettings dds;
  std::vector<ComponentSpec> components;  // in file order, includes first

  // The distinct `process:` values in graph order ("main" for components without one).
  std::vector<std::string> processes() const;
};

inline constexpr const char* kDefaultProcess = "main";
// The process a component runs in under `canopy launch`.
inline std::string process_of(const ComponentSpec& c) {
  return c.process.empty() ? kDefaultProcess : c.process;
}

// A `--set instance.param=value` from the command line.
struct ParamOverride {
  std::string instance;
  std::string param;   // dotted
  std::string value;   // YAML text
  std::string source;  // the argument as given, for messages
};
// Parses "inst.param=value"; nullopt with `why` when malformed.
std::optional<ParamOverride> parse_param_override(const std::string& text, std::string* why);

struct LoadOptions {
  std::vector<ParamOverride> overrides;
  // Extra folders searched for `params_file:` after the graph's own folder and
  // ../configs next to it (CANOPY_CONFIG_PATH adds more).
  std::vector<std::string> config_dirs;
};

// Reads and checks the graph file. All problems found are in the thrown
// ValidationError; problems needing the components' schemas are checked later.
GraphSpec load_graph(const std::string& path, const LoadOptions& options = {});

}  // namespace canopy::detail
