#include "cli_common.hpp"

#include <iostream>

#include "plugin_loader.hpp"

namespace canopy::cli {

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
  try {
    detail::load_plugins(folders, registry);
  } catch (const std::runtime_error& e) {
    detail::Diagnostics plugin_error;
    plugin_error.error({"plugins", 0, 0}, e.what(), "rebuild or remove the library named above");
    throw detail::ValidationError(plugin_error);
  }
  return registry;
}

std::unique_ptr<detail::BuiltGraph> load_and_build(const ParsedArgs& args,
                                                   const detail::ComponentRegistry& registry,
                                                   const detail::BuildOptions& build) {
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
  return detail::build_graph(detail::load_graph(args.positional[0], options), registry, build);
}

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
  } catch (const std::invalid_argument& e) {
    std::cerr << "canopy: " << subject << ": " << e.what() << '\n';
    return ExitCode::usage;
  } catch (const std::exception& e) {
    std::cerr << "canopy: " << subject << ": " << e.what() << '\n';
    return ExitCode::runtime_failure;
  }
}

}  // namespace canopy::cli
