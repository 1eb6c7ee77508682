// Turns a loaded GraphSpec into configured component runtimes wired to topics,
// checking everything that needs the components' declarations: known types,
// parameters against their schema, port names, one message type per topic,
// required inputs bound. Nothing is started here: `canopy check` stops after it.
#pragma once

#include <memory>
#include <vector>

#include "component_runtime.hpp"
#include "graph_spec.hpp"
#include "registry.hpp"
#include "topic.hpp"

namespace canopy::detail {

// A topic that crosses the process boundary (or is exported) and goes over DDS.
struct BridgedTopic {
  std::string topic;
  std::string type;
  bool outgoing = false;  // a publisher is here: write what it publishes to DDS
  bool incoming = false;  // subscribers are here but no publisher: read from DDS
};

struct BuiltGraph {
  GraphSpec spec;
  std::string process;  // the process this part runs in ("main" for all of a single process)
  std::unique_ptr<Bus> bus = std::make_unique<Bus>();
  std::vector<std::unique_ptr<ComponentRuntime>> components;  // this process's, in graph order
  ComponentRuntime* clock_owner = nullptr;
  std::vector<BridgedTopic> bridged_topics;
};

struct BuildOptions {
  // Build only this process's components (`canopy launch` runs one host per process);
  // nullopt = all of them in this process.
  std::optional<std::string> process;
};

// Throws ValidationError with every problem found.
std::unique_ptr<BuiltGraph> build_graph(GraphSpec spec, const ComponentRegistry& registry,
                                        const BuildOptions& options = {});

}  // namespace canopy::detail
