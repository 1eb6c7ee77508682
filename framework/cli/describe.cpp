// `canopy components [TYPE]`: what each type declares, read by configuring a
// throw-away instance with default parameters (configure only declares). A type that
// needs a parameter set (a file) is described as far as it got, with why it stopped.
#include <iostream>

#include "cli_common.hpp"
#include "commands.hpp"
#include "context_state.hpp"
#include "diagnostics.hpp"

namespace canopy::cli {

namespace {

void describe_type(const detail::RegisteredType& type) {
  const auto& entry = type.entry;
  std::cout << entry.type_name << " — " << entry.description << "\n  from " << type.origin << '\n';
  Context context(std::make_unique<detail::ContextState>("describe", entry.type_name,
                                                         std::map<std::string, detail::ProvidedParam>{},
                                                         /*owns_clock=*/false));
  auto instance = entry.create();
  std::string stopped;
  try {
    instance->configure(context);
  } catch (const std::exception& e) {
    stopped = e.what();
  }
  const auto& declared = detail::state_of(context);
  std::cout << "  inputs:\n";
  if (declared.inputs.empty()) std::cout << "    (none)\n";
  for (const auto& in : declared.inputs) {
    std::cout << "    " << in.port << ": " << in.type << (in.options.required ? "" : " (optional)")
              << ", queue " << in.options.queue_depth << " " << to_string(in.options.policy)
              << (in.options.description.empty() ? "" : " — " + in.options.description) << '\n';
  }
  std::cout << "  outputs:\n";
  if (declared.outputs.empty()) std::cout << "    (none)\n";
  for (const auto& out : declared.outputs) {
    std::cout << "    " << out.port << ": " << out.type
              << (out.description.empty() ? "" : " — " + out.description) << '\n';
  }
  std::cout << "  timers:\n";
  if (declared.timers.empty()) std::cout << "    (none)\n";
  for (const auto& t : declared.timers) {
    std::cout << "    " << t.name << " every " << to_string(Time{t.period.count()})
              << " (default parameters)\n";
  }
  std::cout << "  parameters:\n";
  if (declared.params.empty()) std::cout << "    (none)\n";
  for (const auto& p : declared.params) {
    const std::string bounds = describe(p.spec.bounds);
    std::cout << "    " << p.spec.name << ": " << to_string(p.spec.type) << " = "
              << to_string(p.spec.default_value) << (bounds.empty() ? "" : "  (" + bounds + ")")
              << "\n        " << p.spec.description << '\n';
  }
  if (!stopped.empty()) std::cout << "  (configure with default parameters stopped: " << stopped << ")\n";
}

}  // namespace

ExitCode components_command(const std::vector<std::string>& raw) {
  const std::vector<OptionSpec> options = {{"--plugin-path", true, true, "load plugins from DIR too"},
                                           {"--help", false, false, "show this help"}};
  try {
    const auto args = parse_args(raw, options);
    if (args.has("--help")) {
      std::cout << "usage: canopy components [TYPE]\n\noptions:\n" << format_options(options);
      return ExitCode::ok;
    }
    const detail::ComponentRegistry registry = load_registry(args);
    if (args.positional.empty()) {
      for (const auto& name : registry.type_names()) {
        std::cout << name << " — " << registry.find(name)->entry.description << '\n';
      }
      return ExitCode::ok;
    }
    for (const auto& name : args.positional) {
      const auto* type = registry.find(name);
      if (type == nullptr) {
        std::cerr << "canopy: unknown component type '" << name
                  << "'; known types: " << detail::join_candidates(name, registry.type_names()) << '\n';
        return ExitCode::usage;
      }
      describe_type(*type);
    }
    return ExitCode::ok;
  } catch (const UsageError& e) {
    std::cerr << "canopy: " << e.what() << " (see --help)\n";
    return ExitCode::usage;
  } catch (const std::exception& e) {
    std::cerr << "canopy: " << e.what() << '\n';
    return ExitCode::invalid_graph;
  }
}

}  // namespace canopy::cli
