#include "graph_builder.hpp"

#include <map>

#include "log_output.hpp"

namespace canopy::detail {

namespace {

struct TopicUse {
  std::string type;
  std::string end;  // "output 'out' of 'source'"
  SourceLocation where;
};

template <class Declarations>
std::vector<std::string> port_names(const Declarations& declarations) {
  std::vector<std::string> names;
  for (const auto& d : declarations) names.push_back(d.port + " (" + d.type + ")");
  return names;
}

class GraphBuilder {
 public:
  GraphBuilder(GraphSpec spec, const ComponentRegistry& registry)
      : graph_(std::make_unique<BuiltGraph>()), registry_(registry) {
    graph_->spec = std::move(spec);
  }

  std::unique_ptr<BuiltGraph> build() {
    for (const auto& component : graph_->spec.components) create(component);
    for (const auto& runtime : graph_->components) check_ports(*runtime);
    if (!diagnostics_.ok()) throw ValidationError(diagnostics_);
    wire();
    return std::move(graph_);
  }

 private:
  void create(const ComponentSpec& component) {
    if (component.type.empty()) return;  // reported by the loader
    const RegisteredType* type = registry_.find(component.type);
    if (type == nullptr) {
      diagnostics_.error(
          component.type_where,
          "unknown component type '" + component.type + "' for instance '" + component.name + "'",
          "known types: " + join_candidates(component.type, registry_.type_names()));
      return;
    }
    auto runtime = std::make_unique<ComponentRuntime>(component, *type, graph_->spec.on_error, *graph_->bus);
    runtime->configure();
    diagnostics_.append(runtime->diagnostics());
    if (component.owns_clock) graph_->clock_owner = runtime.get();
    graph_->components.push_back(std::move(runtime));
  }

  void use_topic(const std::string& topic, const std::string& type, const std::string& end,
                 const SourceLocation& where) {
    const auto [it, inserted] = topics_.emplace(topic, TopicUse{type, end, where});
    if (!inserted && it->second.type != type) {
      diagnostics_.error(where,
                         "topic " + topic + " is bound to " + end + " of type " + type + ", but also to " +
                             it->second.end + " of type " + it->second.type + " (" + it->second.where.str() +
                             ")",
                         "one topic carries one message type: rename one of the topics");
    }
  }

  void check_ports(const ComponentRuntime& runtime) {
    const auto& spec = runtime.spec();
    const auto& declared = runtime.declared();
    for (const auto& binding : spec.inputs) {
      const auto it = std::find_if(declared.inputs.begin(), declared.inputs.end(),
                                   [&](const auto& d) { return d.port == binding.port; });
      if (it == declared.inputs.end()) {
        diagnostics_.error(
            binding.where,
            "instance '" + spec.name + "' (type " + spec.type + ") has no input port '" + binding.port + "'",
            "input ports: " + join_candidates(binding.port, port_names(declared.inputs)));
        continue;
      }
      use_topic(binding.topic, it->type, "input '" + binding.port + "' of '" + spec.name + "'",
                binding.where);
    }
    for (const auto& binding : spec.outputs) {
      const auto it = std::find_if(declared.outputs.begin(), declared.outputs.end(),
                                   [&](const auto& d) { return d.port == binding.port; });
      if (it == declared.outputs.end()) {
        diagnostics_.error(
            binding.where,
            "instance '" + spec.name + "' (type " + spec.type + ") has no output port '" + binding.port + "'",
            "output ports: " + join_candidates(binding.port, port_names(declared.outputs)));
        continue;
      }
      use_topic(binding.topic, it->type, "output '" + binding.port + "' of '" + spec.name + "'",
                binding.where);
    }
    for (const auto& input : declared.inputs) {
      if (!input.options.required) continue;
      const bool bound = std::any_of(spec.inputs.begin(), spec.inputs.end(),
                                     [&](const auto& b) { return b.port == input.port; });
      if (!bound) {
        diagnostics_.error(spec.where,
                           "required input '" + input.port + "' (" + input.type + ") of instance '" +
                               spec.name + "' is not bound to a topic",
                           "add `inputs: {" + input.port + ": /some/topic}` to '" + spec.name + "'");
      }
    }
  }

  void wire() {
    const bool lockstep = graph_->spec.executor == ExecutorKind::lockstep;
    std::map<std::string, bool> published;
    for (auto& runtime : graph_->components) {
      const auto& spec = runtime->spec();
      for (const auto& binding : spec.outputs) {
        runtime->bind_output(binding.port, graph_->bus->topic(binding.topic, topics_.at(binding.topic).type));
        published[binding.topic] = true;
      }
      for (const auto& binding : spec.inputs) {
        const auto& declared = runtime->declared().inputs;
        const auto it = std::find_if(declared.begin(), declared.end(),
                                     [&](const auto& d) { return d.port == binding.port; });
        runtime->bind_input(binding.port, graph_->bus->topic(binding.topic, it->type),
                            binding.queue_depth.value_or(it->options.queue_depth),
                            binding.policy.value_or(it->options.policy), lockstep);
      }
    }
    for (const auto& [topic, use] : topics_) {
      if (!published.contains(topic)) {
        write_log_line(LogLevel::warn, "graph", std::nullopt,
                       use.where.str() + ": topic " + topic + " has no publisher in this graph");
      }
    }
  }

  std::unique_ptr<BuiltGraph> graph_;
  const ComponentRegistry& registry_;
  Diagnostics diagnostics_;
  std::map<std::string, TopicUse> topics_;
};

}  // namespace

std::unique_ptr<BuiltGraph> build_graph(GraphSpec spec, const ComponentRegistry& registry) {
  return GraphBuilder(std::move(spec), registry).build();
}

}  // namespace canopy::detail
