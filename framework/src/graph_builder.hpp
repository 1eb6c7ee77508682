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

struct BuiltGraph {
  GraphSpec spec;
  std::unique_ptr<Bus> bus = std::make_unique<Bus>();
  std::vector<std::unique_ptr<ComponentRuntime>> components;  // in graph order
  ComponentRuntime* clock_owner = nullptr;
};

// Throws ValidationError with every problem found.
std::unique_ptr<BuiltGraph> build_graph(GraphSpec spec, const ComponentRegistry& registry);

}  // namespace canopy::detail
