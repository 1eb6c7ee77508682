#include <cstdlib>
#include <filesystem>
#include <functional>
#include <set>
#include <sstream>

#include "graph_spec.hpp"
#include "yaml_values.hpp"

namespace canopy::detail {

namespace fs = std::filesystem;

std::string_view to_string(ClockKind kind) { return kind == ClockKind::sim ? "sim" : "system"; }
std::string_view to_string(ExecutorKind kind) {
  return kind == ExecutorKind::lockstep ? "lockstep" : "threaded";
}
std::string_view to_string(ErrorPolicy policy) {
  switch (policy) {
    case ErrorPolicy::stop:
      return "stop";
    case ErrorPolicy::restart:
      return "restart";
    case ErrorPolicy::ignore:
      return "ignore";
  }
  return "?";
}

std::optional<ParamOverride> parse_param_override(const std::string& text, std::string* why) {
  const auto eq = text.find('=');
  const auto dot = text.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot == 0 || dot + 1 >= eq) {
    *why = "expected --set INSTANCE.PARAM=VALUE, got '" + text + "'";
    return std::nullopt;
  }
  return ParamOverride{text.substr(0, dot), text.substr(dot + 1, eq - dot - 1), text.substr(eq + 1),
                       "--set " + text};
}

namespace {

bool valid_instance_name(const std::string& name) {
  if (name.empty() || !(std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_')) {
    return false;
  }
  return std::all_of(name.begin(), name.end(),
                     [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

// ROS 2 style absolute topic names: /a/b_c, no empty segments, no trailing slash.
bool valid_topic_name(const std::string& name) {
  if (name.size() < 2 || name[0] != '/' || name.back() == '/') return false;
  for (std::size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    if (c == '/') {
      if (i + 1 < name.size() && name[i + 1] == '/') return false;
      if (i + 1 < name.size() && std::isdigit(static_cast<unsigned char>(name[i + 1]))) return false;
    } else if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) {
      return false;
    }
  }
  return true;
}

class GraphLoader {
 public:
  explicit GraphLoader(const LoadOptions& options) : options_(options) {}

  GraphSpec load(const std::string& path) {
    GraphSpec graph;
    graph.file = path;
    graph.name = fs::path(path).stem().string();
    load_file(path, graph, /*top_level=*/true, SourceLocation{path, 0, 0});
    apply_overrides(graph);
    check_clock(graph);
    if (!diagnostics_.ok()) throw ValidationError(diagnostics_);
    return graph;
  }

 private:
  std::optional<YAML::Node> parse(const std::string& path, const SourceLocation& referenced_at) {
    if (!fs::is_regular_file(path)) {
      diagnostics_.error(referenced_at, "file not found: " + path,
                         "paths are relative to the file that names them");
      return std::nullopt;
    }
    try {
      return YAML::LoadFile(path);
    } catch (const YAML::ParserException& e) {
      diagnostics_.error(SourceLocation{path, e.mark.line + 1, e.mark.column + 1},
                         "YAML syntax error: " + e.msg);
    } catch (const YAML::Exception& e) {
      diagnostics_.error(SourceLocation{path, 0, 0}, std::string("cannot read YAML: ") + e.what());
    }
    return std::nullopt;
  }

  // Iterates a map's entries, reporting duplicated keys (yaml-cpp keeps them silently).
  void for_each_entry(
      const YAML::Node& map, const std::string& file, const std::string& what,
      const std::function<void(const std::string&, const YAML::Node&, const YAML::Node&)>& visit) {
    std::map<std::string, SourceLocation> seen;
    for (const auto& entry : map) {
      const std::string key = entry.first.Scalar();
      const SourceLocation where = location_of(entry.first, file);
      if (const auto it = seen.find(key); it != seen.end()) {
        diagnostics_.error(where, "duplicate " + what + " '" + key + "'",
                           "first defined at " + it->second.str());
        continue;
      }
      seen.emplace(key, where);
      visit(key, entry.first, entry.second);
    }
  }

  bool expect_map(const YAML::Node& node, const std::string& file, const std::string& what) {
    if (node.IsMap()) return true;
    diagnostics_.error(location_of(node, file), what + " must be a map, got " + yaml_excerpt(node));
    return false;
  }

  template <class Enum>
  void read_enum(const YAML::Node& node, const std::string& file, const std::string& key,
                 const std::vector<std::pair<std::string, Enum>>& choices, Enum* out) {
    std::vector<std::string> names;
    for (const auto& [name, value] : choices) {
      if (node.IsScalar() && node.Scalar() == name) {
        *out = value;
        return;
      }
      names.push_back(name);
    }
    diagnostics_.error(
        location_of(node, file),
        "'" + key + "' must be one of: " + join_candidates("", names) + ", got " + yaml_excerpt(node));
  }

  std::optional<double> read_number(const YAML::Node& node, const std::string& file, const std::string& key,
                                    double min) {
    std::string why;
    const auto value = param_value_from_yaml(node, ParamType::real, &why);
    if (!value) {
      diagnostics_.error(location_of(node, file), "'" + key + "': " + why);
      return std::nullopt;
    }
    const double v = std::get<double>(*value);
    if (v < min) {
      std::ostringstream out;
      out << "'" << key << "' must be >= " << min << ", got " << v;
      diagnostics_.error(location_of(node, file), out.str());
      return std::nullopt;
    }
    return v;
  }

  void load_file(const std::string& path, GraphSpec& graph, bool top_level,
                 const SourceLocation& referenced_at) {
    const std::string canonical = fs::weakly_canonical(path).string();
    if (std::find(include_stack_.begin(), include_stack_.end(), canonical) != include_stack_.end()) {
      diagnostics_.error(referenced_at, "include cycle: " + path + " includes itself");
      return;
    }
    const auto root = parse(path, referenced_at);
    if (!root) return;
    if (root->IsNull()) {
      diagnostics_.error(SourceLocation{path, 1, 1}, "empty graph file");
      return;
    }
    if (!expect_map(*root, path, "a graph file")) return;
    include_stack_.push_back(canonical);

    static const std::vector<std::string> top_keys = {
        "graph",        "clock",   "executor", "realtime_factor", "on_error", "stop_timeout_s",
        "job_jitter_s", "extends", "include",  "components",      "dds"};
    static const std::vector<std::string> include_keys = {"include", "components"};
    const auto& allowed = top_level ? top_keys : include_keys;
    // The graph extended comes first, whatever the key order: this file's settings
    // override its settings, and this file's components join its components.
    if (top_level && root->IsMap() && (*root)["extends"]) load_extends((*root)["extends"], path, graph);

    for_each_entry(
        *root, path, "key", [&](const std::string& key, const YAML::Node& key_node, const YAML::Node& value) {
          if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
            const bool graph_setting =
                !top_level && std::find(top_keys.begin(), top_keys.end(), key) != top_keys.end();
            diagnostics_.error(location_of(key_node, path),
                               graph_setting
                                   ? "'" + key + "' is a graph setting, not allowed in an included file"
                                   : "unknown key '" + key + "'",
                               graph_setting ? "set it in the top-level graph " + graph.file
                                             : "valid keys: " + join_candidates(key, allowed));
            return;
          }
          if (key == "graph") {
            graph.name = value.Scalar();
          } else if (key == "clock") {
            graph.clock_where = location_of(value, path);
            read_enum<ClockKind>(value, path, key, {{"system", ClockKind::system}, {"sim", ClockKind::sim}},
                                 &graph.clock);
          } else if (key == "executor") {
            graph.executor_where = location_of(value, path);
            read_enum<ExecutorKind>(
                value, path, key,
                {{"threaded", ExecutorKind::threaded}, {"lockstep", ExecutorKind::lockstep}},
                &graph.executor);
          } else if (key == "realtime_factor") {
            if (auto v = read_number(value, path, key, 0.0)) graph.realtime_factor = *v;
          } else if (key == "stop_timeout_s") {
            if (auto v = read_number(value, path, key, 0.0)) graph.stop_timeout = seconds_to_duration(*v);
          } else if (key == "job_jitter_s") {
            if (auto v = read_number(value, path, key, 0.0)) graph.job_jitter = seconds_to_duration(*v);
          } else if (key == "on_error") {
            read_enum<ErrorPolicy>(value, path, key,
                                   {{"stop", ErrorPolicy::stop},
                                    {"restart", ErrorPolicy::restart},
                                    {"ignore", ErrorPolicy::ignore}},
                                   &graph.on_error);
          } else if (key == "extends") {
            // loaded first, above
          } else if (key == "include") {
            load_includes(value, path, graph);
          } else if (key == "components") {
            if (expect_map(value, path, "'components'")) load_components(value, path, graph);
          } else if (key == "dds") {
            graph.dds.where = location_of(key_node, path);
            if (expect_map(value, path, "'dds'")) load_dds(value, path, graph.dds);
          }
        });
    include_stack_.pop_back();
  }

  void load_dds(const YAML::Node& dds, const std::string& path, DdsSettings& settings) {
    static const std::vector<std::string> keys = {"discovery", "export", "qos"};
    for_each_entry(
        dds, path, "key", [&](const std::string& key, const YAML::Node& key_node, const YAML::Node& value) {
          if (key == "discovery") {
            if (const auto d = discovery_from_string(value.Scalar()); d && value.IsScalar()) {
              settings.discovery = *d;
            } else {
              diagnostics_.error(
                  location_of(value, path),
                  "'discovery' must be one of: localhost, subnet, off, got " + yaml_excerpt(value));
            }
          } else if (key == "export") {
            if (!value.IsSequence()) {
              diagnostics_.error(location_of(value, path), "'export' must be a list of topics");
              return;
            }
            for (const auto& topic : value) {
              if (check_topic(topic.Scalar(), location_of(topic, path)))
                settings.export_topics.push_back(topic.Scalar());
            }
          } else if (key == "qos") {
            if (expect_map(value, path, "'qos'")) load_qos(value, path, settings);
          } else {
            diagnostics_.error(location_of(key_node, path), "unknown key '" + key + "' in 'dds'",
                               "valid keys: " + join_candidates(key, keys));
          }
        });
  }

  void load_qos(const YAML::Node& qos, const std::string& path, DdsSettings& settings) {
    static const std::vector<std::string> keys = {"reliability", "depth", "durability"};
    for_each_entry(qos, path, "topic",
                   [&](const std::string& topic, const YAML::Node& topic_key, const YAML::Node& body) {
                     if (!check_topic(topic, location_of(topic_key, path)) ||
                         !expect_map(body, path, "the QoS of " + topic))
                       return;
                     TopicQosOverride q;
                     for_each_entry(
                         body, path, "key",
                         [&](const std::string& key, const YAML::Node& key_node, const YAML::Node& v) {
                           if (key == "reliability") {
                             if (v.Scalar() == "reliable") {
                               q.reliability = Reliability::reliable;
                             } else if (v.Scalar() == "best_effort") {
                               q.reliability = Reliability::best_effort;
                             } else {
                               diagnostics_.error(
                                   location_of(v, path),
                                   "'reliability' must be reliable or best_effort, got " + yaml_excerpt(v));
                             }
                           } else if (key == "depth") {
                             if (auto d = read_number(v, path, key, 1.0))
                               q.depth = static_cast<std::size_t>(*d);
                           } else if (key == "durability") {
                             if (v.Scalar() == "volatile") {
                               q.durability = Durability::volatile_;
                             } else if (v.Scalar() == "transient_local") {
                               q.durability = Durability::transient_local;
                             } else {
                               diagnostics_.error(location_of(v, path),
                                                  "'durability' must be volatile or transient_local, got " +
                                                      yaml_excerpt(v));
                             }
                           } else {
                             diagnostics_.error(location_of(key_node, path), "unknown QoS key '" + key + "'",
                                                "valid keys: " + join_candidates(key, keys));
                           }
                         });
                     settings.qos[topic] = q;
                   });
  }

  void load_includes(const YAML::Node& value, const std::string& path, GraphSpec& graph) {
    std::vector<YAML::Node> items;
    if (value.IsScalar()) {
      items.push_back(value);
    } else if (value.IsSequence()) {
      for (const auto& item : value) items.push_back(item);
    } else {
      diagnostics_.error(location_of(value, path), "'include' must be a file name or a list of them");
      return;
    }
    for (const auto& item : items) {
      if (item.IsMap()) {
        load_except(item, path, graph, /*top_level=*/false);
        continue;
      }
      if (!item.IsScalar()) {
        diagnostics_.error(location_of(item, path),
                           "an include is a file name or {file: F, except: [instances]}");
        continue;
      }
      const fs::path included = fs::path(path).parent_path() / item.Scalar();
      load_file(included.string(), graph, /*top_level=*/false, location_of(item, path));
    }
  }

  // extends: F or {file: F, except: [a, b]}: the whole top-level graph F (its settings,
  // includes and components; without instances a and b), which this graph then changes —
  // an experiment's variant of a launch graph says only what differs.
  void load_extends(const YAML::Node& value, const std::string& path, GraphSpec& graph) {
    if (value.IsScalar()) {
      load_file((fs::path(path).parent_path() / value.Scalar()).string(), graph, /*top_level=*/true,
                location_of(value, path));
    } else if (value.IsMap()) {
      load_except(value, path, graph, /*top_level=*/true);
    } else {
      diagnostics_.error(location_of(value, path),
                         "'extends' must be a graph file or {file: F, except: [instances]}");
    }
  }

  // {file: F, except: [a, b]}: F's components without the named ones, which the including
  // graph then defines its own way (e.g. another estimator with other parameters). F is a
  // top-level graph (extends) or components only (include).
  void load_except(const YAML::Node& item, const std::string& path, GraphSpec& graph, bool top_level) {
    const std::string what = top_level ? "extends" : "include";
    const std::string form = what + ": a file name or {file: F, except: [instances]}";
    std::string file;
    std::vector<std::pair<std::string, SourceLocation>> excepted;
    for_each_entry(item, path, "key",
                   [&](const std::string& key, const YAML::Node& key_node, const YAML::Node& v) {
                     if (key == "file" && v.IsScalar()) {
                       file = v.Scalar();
                     } else if (key == "except" && v.IsSequence()) {
                       for (const auto& name : v)
                         excepted.emplace_back(name.Scalar(), location_of(name, path));
                     } else {
                       diagnostics_.error(location_of(key_node, path),
                                          "unknown or malformed " + what + " key '" + key + "'", form);
                     }
                   });
    if (file.empty()) {
      diagnostics_.error(location_of(item, path), what + " without 'file'", form);
      return;
    }
    const std::size_t before = graph.components.size();
    load_file((fs::path(path).parent_path() / file).string(), graph, top_level, location_of(item, path));
    for (const auto& [name, where] : excepted) {
      const auto it =
          std::find_if(graph.components.begin() + static_cast<std::ptrdiff_t>(before), graph.components.end(),
                       [&](const ComponentSpec& c) { return c.name == name; });
      if (it == graph.components.end()) {
        std::vector<std::string> names;
        for (auto c = graph.components.begin() + static_cast<std::ptrdiff_t>(before);
             c != graph.components.end(); ++c)
          names.push_back(c->name);
        diagnostics_.error(where, "except: " + file + " has no instance '" + name + "'",
                           "its instances: " + join_candidates(name, names));
        continue;
      }
      graph.components.erase(it);
    }
  }

  void load_components(const YAML::Node& components, const std::string& path, GraphSpec& graph) {
    for_each_entry(components, path, "instance",
                   [&](const std::string& name, const YAML::Node& key, const YAML::Node& body) {
                     const SourceLocation where = location_of(key, path);
                     if (!valid_instance_name(name)) {
                       diagnostics_.error(where, "invalid instance name '" + name + "'",
                                          "use letters, digits and '_', starting with a letter or '_'");
                       return;
                     }
                     for (const auto& other : graph.components) {
                       if (other.name == name) {
                         diagnostics_.error(where, "duplicate instance '" + name + "'",
                                            "first defined at " + other.where.str());
                         return;
                       }
                     }
                     if (!expect_map(body, path, "instance '" + name + "'")) return;
                     ComponentSpec spec;
                     spec.name = name;
                     spec.where = where;
                     load_component(body, path, spec);
                     graph.components.push_back(std::move(spec));
                   });
  }

  void load_component(const YAML::Node& body, const std::string& path, ComponentSpec& spec) {
    static const std::vector<std::string> keys = {"type",    "params",  "params_file", "inputs",
                                                  "outputs", "process", "owns_clock"};
    std::map<std::string, ProvidedParam> inline_params;
    std::vector<YAML::Node> params_files;
    for_each_entry(body, path, "key",
                   [&](const std::string& key, const YAML::Node& key_node, const YAML::Node& value) {
                     if (key == "type") {
                       spec.type = value.Scalar();
                       spec.type_where = location_of(value, path);
                     } else if (key == "params") {
                       if (expect_map(value, path, "'params'"))
                         flatten_params(value, path, "", inline_params);
                     } else if (key == "params_file") {
                       if (value.IsSequence()) {
                         for (const auto& f : value) params_files.push_back(f);
                       } else {
                         params_files.push_back(value);
                       }
                     } else if (key == "inputs") {
                       if (expect_map(value, path, "'inputs'")) load_inputs(value, path, spec);
                     } else if (key == "outputs") {
                       if (expect_map(value, path, "'outputs'")) load_outputs(value, path, spec);
                     } else if (key == "process") {
                       spec.process = value.Scalar();
                     } else if (key == "owns_clock") {
                       std::string why;
                       if (auto v = param_value_from_yaml(value, ParamType::boolean, &why)) {
                         spec.owns_clock = std::get<bool>(*v);
                       } else {
                         diagnostics_.error(location_of(value, path), "'owns_clock': " + why);
                       }
                     } else {
                       diagnostics_.error(location_of(key_node, path),
                                          "unknown key '" + key + "' in instance '" + spec.name + "'",
                                          "valid keys: " + join_candidates(key, keys));
                     }
                   });
    if (spec.type.empty()) {
      diagnostics_.error(spec.where, "instance '" + spec.name + "' has no 'type'",
                         "add e.g. 'type: family.variant' (see `canopy components`)");
    }
    for (const auto& file : params_files) load_params_file(file, path, spec.params);
    for (auto& [name, value] : inline_params) spec.params[name] = std::move(value);
  }

  void flatten_params(const YAML::Node& map, const std::string& file, const std::string& prefix,
                      std::map<std::string, ProvidedParam>& out) {
    for_each_entry(map, file, "parameter",
                   [&](const std::string& key, const YAML::Node& key_node, const YAML::Node& value) {
                     const std::string name = prefix.empty() ? key : prefix + "." + key;
                     if (value.IsMap()) {
                       flatten_params(value, file, name, out);
                     } else {
                       out[name] = ProvidedParam{value, location_of(value.IsNull() ? key_node : value, file)};
                     }
                   });
  }

  void load_params_file(const YAML::Node& file_node, const std::string& graph_path,
                        std::map<std::string, ProvidedParam>& out) {
    const std::string name = file_node.Scalar();
    const SourceLocation where = location_of(file_node, graph_path);
    std::vector<fs::path> candidates = {fs::path(graph_path).parent_path() / name,
                                        fs::path(graph_path).parent_path() / ".." / "configs" / name};
    for (const auto& dir : options_.config_dirs) candidates.push_back(fs::path(dir) / name);
    if (const char* env = std::getenv("CANOPY_CONFIG_PATH")) {
      std::stringstream dirs(env);
      for (std::string dir; std::getline(dirs, dir, ':');) {
        if (!dir.empty()) candidates.push_back(fs::path(dir) / name);
      }
    }
    for (const auto& candidate : candidates) {
      if (!fs::is_regular_file(candidate)) continue;
      const auto root = parse(candidate.string(), where);
      if (root && !root->IsNull() && expect_map(*root, candidate.string(), "a params file")) {
        flatten_params(*root, candidate.string(), "", out);
      }
      return;
    }
    std::string searched;
    for (const auto& c : candidates) searched += (searched.empty() ? "" : ", ") + c.string();
    diagnostics_.error(where, "params file not found: " + name, "searched: " + searched);
  }

  void load_inputs(const YAML::Node& inputs, const std::string& path, ComponentSpec& spec) {
    for_each_entry(inputs, path, "input port",
                   [&](const std::string& port, const YAML::Node& key, const YAML::Node& value) {
                     InputBinding binding{port, {}, std::nullopt, std::nullopt, location_of(key, path)};
                     if (value.IsScalar()) {
                       binding.topic = value.Scalar();
                     } else if (value.IsMap()) {
                       load_long_input(value, path, binding);
                     } else {
                       diagnostics_.error(
                           location_of(value, path),
                           "input '" + port + "' of '" + spec.name + "' must be a topic or a map",
                           "e.g. `" + port + ": /topic` or `" + port +
                               ": {topic: /topic, queue_depth: 5, policy: drop_oldest}`");
                       return;
                     }
                     if (check_topic(binding.topic, location_of(value, path))) spec.inputs.push_back(binding);
                   });
  }

  void load_long_input(const YAML::Node& value, const std::string& path, InputBinding& binding) {
    static const std::vector<std::string> keys = {"topic", "queue_depth", "policy"};
    for_each_entry(
        value, path, "key", [&](const std::string& key, const YAML::Node& key_node, const YAML::Node& v) {
          if (key == "topic") {
            binding.topic = v.Scalar();
          } else if (key == "queue_depth") {
            if (auto d = read_number(v, path, key, 1.0)) binding.queue_depth = static_cast<std::size_t>(*d);
          } else if (key == "policy") {
            if (auto p = queue_policy_from_string(v.Scalar())) {
              binding.policy = *p;
            } else {
              diagnostics_.error(location_of(v, path), "unknown queue policy " + yaml_excerpt(v),
                                 "valid policies: drop_oldest, block");
            }
          } else {
            diagnostics_.error(location_of(key_node, path), "unknown key '" + key + "' in input binding",
                               "valid keys: " + join_candidates(key, keys));
          }
        });
  }

  void load_outputs(const YAML::Node& outputs, const std::string& path, ComponentSpec& spec) {
    for_each_entry(outputs, path, "output port",
                   [&](const std::string& port, const YAML::Node& key, const YAML::Node& value) {
                     if (!value.IsScalar()) {
                       diagnostics_.error(location_of(value, path), "output '" + port + "' of '" + spec.name +
                                                                        "' must be a topic name");
                       return;
                     }
                     if (check_topic(value.Scalar(), location_of(value, path))) {
                       spec.outputs.push_back({port, value.Scalar(), location_of(key, path)});
                     }
                   });
  }

  bool check_topic(const std::string& topic, const SourceLocation& where) {
    if (valid_topic_name(topic)) return true;
    diagnostics_.error(where, "invalid topic name '" + topic + "'",
                       "topics are absolute, like /cam/stereo: '/'-separated segments of letters, "
                       "digits and '_', not starting with a digit");
    return false;
  }

  void apply_overrides(GraphSpec& graph) {
    for (const auto& o : options_.overrides) {
      const SourceLocation where{o.source, 0, 0};
      auto it = std::find_if(graph.components.begin(), graph.components.end(),
                             [&](const ComponentSpec& c) { return c.name == o.instance; });
      if (it == graph.components.end()) {
        std::vector<std::string> names;
        for (const auto& c : graph.components) names.push_back(c.name);
        diagnostics_.error(where, "no instance '" + o.instance + "' in graph " + graph.file,
                           "instances: " + join_candidates(o.instance, names));
        continue;
      }
      try {
        it->params[o.param] = ProvidedParam{YAML::Load(o.value), where};
      } catch (const YAML::Exception& e) {
        diagnostics_.error(where, "cannot parse value '" + o.value + "': " + e.what());
      }
    }
  }

  void check_clock(const GraphSpec& graph) {
    std::vector<const ComponentSpec*> owners;
    for (const auto& c : graph.components) {
      if (c.owns_clock) owners.push_back(&c);
    }
    if (owners.size() > 1) {
      diagnostics_.error(owners[1]->where,
                         "two clock owners: '" + owners[0]->name + "' (" + owners[0]->where.str() +
                             ") and '" + owners[1]->name + "'",
                         "exactly one component may have owns_clock: true");
    }
    if (graph.clock == ClockKind::sim && owners.empty()) {
      diagnostics_.error(
          graph.clock_where, "clock: sim needs a component with owns_clock: true",
          "mark the simulator (or another clock source) owns_clock: true, or use clock: system");
    }
    if (graph.clock == ClockKind::system && !owners.empty()) {
      diagnostics_.error(
          owners[0]->where,
          "instance '" + owners[0]->name + "' has owns_clock: true but the graph uses clock: system",
          "set clock: sim at the top of " + graph.file);
    }
    if (graph.executor == ExecutorKind::lockstep && graph.clock != ClockKind::sim) {
      diagnostics_.error(graph.executor_where, "executor: lockstep needs clock: sim",
                         "lockstep advances a simulated clock; use executor: threaded with clock: system");
    }
    if (graph.executor == ExecutorKind::threaded && graph.clock == ClockKind::sim &&
        graph.realtime_factor <= 0) {
      diagnostics_.error(graph.executor_where, "executor: threaded with clock: sim needs realtime_factor > 0",
                         "use executor: lockstep to run as fast as possible");
    }
  }

  const LoadOptions& options_;
  Diagnostics diagnostics_;
  std::vector<std::string> include_stack_;
};

}  // namespace

std::vector<std::string> GraphSpec::processes() const {
  std::vector<std::string> names;
  for (const auto& c : components) {
    const std::string name = process_of(c);
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  }
  return names;
}

GraphSpec load_graph(const std::string& path, const LoadOptions& options) {
  return GraphLoader(options).load(path);
}

}  // namespace canopy::detail
