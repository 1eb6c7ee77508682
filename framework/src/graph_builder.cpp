#include "graph_builder.hpp"

#include <map>
#include <set>

#include "canopy/msgs/type_support.hpp"

#include "log_output.hpp"

namespace canopy::detail {

namespace {

struct TopicUse {
  std::string type;
  std::string end;  // "output 'out' of 'source'"
  SourceLocation where;
};

// Who uses a topic, by process.
struct TopicEnds {
  std::set<std::string> publishers;   // processes
  std::set<std::string> subscribers;  // processes
  SourceLocation where;
  std::string end;
};

template <class Declarations>
std::vector<std::string> port_names(const Declarations& declarations) {
  std::vector<std::string> names;
  for (const auto& d : declarations) names.push_back(d.port + " (" + d.type + ")");
  return names;
}

class GraphBuilder {
 public:
  GraphBuilder(GraphSpec spec, const ComponentRegistry& registry, const BuildOptions& options)
      : graph_(std::make_unique<BuiltGraph>()), registry_(registry), options_(options) {
    graph_->spec = std::move(spec);
    graph_->process = options.process.value_or(kDefaultProcess);
  }

  std::unique_ptr<BuiltGraph> build() {
    if (options_.process) check_process_exists();
    for (const auto& component : graph_->spec.components) create(component);
    for (const auto& runtime : graph_->components) check_ports(*runtime);
    choose_bridges();
    if (!diagnostics_.ok()) throw ValidationError(diagnostics_);
    // Every component was configured for the checks; only this process's run.
    std::erase_if(graph_->components, [&](const auto& runtime) { return !is_local(runtime->spec()); });
    if (graph_->clock_owner != nullptr && !is_local(graph_->clock_owner->spec()))
      graph_->clock_owner = nullptr;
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

  bool is_local(const ComponentSpec& spec) const {
    return !options_.process || process_of(spec) == *options_.process;
  }

  void check_process_exists() {
    const auto names = graph_->spec.processes();
    if (std::find(names.begin(), names.end(), *options_.process) == names.end()) {
      diagnostics_.error({graph_->spec.file, 0, 0}, "graph has no process '" + *options_.process + "'",
                         "processes: " + join_candidates(*options_.process, names));
    }
  }

  // Bridge a topic when it crosses processes, or is exported, and this process
  // publishes it (outgoing) or only subscribes to it (incoming).
  void choose_bridges() {
    std::set<std::string> exported(graph_->spec.dds.export_topics.begin(),
                                   graph_->spec.dds.export_topics.end());
    for (const auto& topic : exported) {
      if (!topics_.contains(topic)) {
        diagnostics_.error(graph_->spec.dds.where,
                           "dds.export names topic " + topic + ", which no port is bound to",
                           "bound topics: " + join_candidates(topic, [&] {
                             std::vector<std::string> names;
                             for (const auto& [name, use] : topics_) names.push_back(name);
                             return names;
                           }()));
      }
    }
    // Without --process everything runs here, and only exported topics go to DDS.
    auto here = [&](const std::string& process) { return !options_.process || process == *options_.process; };
    for (const auto& [topic, ends] : ends_) {
      const bool is_exported = exported.contains(topic);
      const bool publishes_here = std::any_of(ends.publishers.begin(), ends.publishers.end(), here);
      const bool subscribes_here = std::any_of(ends.subscribers.begin(), ends.subscribers.end(), here);
      const bool remote_subscriber = std::any_of(ends.subscribers.begin(), ends.subscribers.end(),
                                                 [&](const auto& p) { return !here(p); });
      const bool remote_publisher = std::any_of(ends.publishers.begin(), ends.publishers.end(),
                                                [&](const auto& p) { return !here(p); });
      const bool outgoing = publishes_here && (is_exported || remote_subscriber);
      const bool incoming = subscribes_here && !publishes_here && (is_exported || remote_publisher);
      if (!outgoing && !incoming) continue;
      const std::string& type = topics_.at(topic).type;
      if (msgs::find_message_type(type) == nullptr) {
        diagnostics_.error(
            ends.where,
            "topic " + topic + " (" + type + ") " +
                (is_exported ? "is exported to DDS" : "crosses processes") +
                ", but its type is not in the IDL message catalog",
            "use a catalog type (see idl/) or keep its publisher and subscribers in one process");
        continue;
      }
      graph_->bridged_topics.push_back({topic, type, outgoing, incoming});
    }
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
      auto& ends = ends_[binding.topic];
      ends.subscribers.insert(process_of(spec));
      if (ends.where.file.empty()) ends.where = binding.where;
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
      auto& ends = ends_[binding.topic];
      ends.publishers.insert(process_of(spec));
      if (ends.where.file.empty()) ends.where = binding.where;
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
    for (const auto& bridged : graph_->bridged_topics) {
      if (bridged.incoming) published[bridged.topic] = true;
    }
    for (const auto& [topic, use] : topics_) {
      const auto& subscribers = ends_.at(topic).subscribers;
      const bool subscribed_here = !options_.process || subscribers.contains(*options_.process);
      if (!published.contains(topic) && subscribed_here) {
        write_log_line(LogLevel::warn, "graph", std::nullopt,
                       use.where.str() + ": topic " + topic + " has no publisher in this graph");
      }
    }
  }

  std::unique_ptr<BuiltGraph> graph_;
  const ComponentRegistry& registry_;
  const BuildOptions& options_;
  Diagnostics diagnostics_;
  std::map<std::string, TopicUse> topics_;
  std::map<std::string, TopicEnds> ends_;
};

}  // namespace

std::unique_ptr<BuiltGraph> build_graph(GraphSpec spec, const ComponentRegistry& registry,
                                        const BuildOptions& options) {
  return GraphBuilder(std::move(spec), registry, options).build();
}

}  // namespace canopy::detail
