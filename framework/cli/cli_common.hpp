// What the `canopy` subcommands share: common options, plugin loading, graph
// loading with --set overrides, and turning framework errors into exit codes.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "command_line.hpp"
#include "graph_builder.hpp"
#include "registry.hpp"

namespace canopy::cli {

extern const OptionSpec kHelp;
extern const OptionSpec kPluginPath;
extern const OptionSpec kSet;

// Prints the usage and returns true when --help was given.
bool wants_help(const ParsedArgs& args, const std::string& usage, const std::vector<OptionSpec>& options);
// Plugins from --plugin-path, CANOPY_PLUGIN_PATH and the build's folder.
detail::ComponentRegistry load_registry(const ParsedArgs& args);
// The GRAPH positional with --set overrides, loaded and built (ValidationError on problems).
std::unique_ptr<detail::BuiltGraph> load_and_build(const ParsedArgs& args,
                                                   const detail::ComponentRegistry& registry,
                                                   const detail::BuildOptions& build = {});
// Runs `body`, turning usage errors, validation errors and failures into messages and exit codes.
ExitCode guarded(const std::string& subject, const std::function<ExitCode()>& body);

}  // namespace canopy::cli
