// The `canopy` subcommands. Each takes its arguments after the subcommand name and
// returns the process exit code; `--help` prints its usage.
#pragma once

#include <string>
#include <vector>

#include "command_line.hpp"

namespace canopy::cli {

struct Command {
  std::string name;
  std::string summary;
  ExitCode (*run)(const std::vector<std::string>& args);
};

const std::vector<Command>& commands();

ExitCode run_command(const std::vector<std::string>& args);
ExitCode launch_command(const std::vector<std::string>& args);
ExitCode topic_command(const std::vector<std::string>& args);
ExitCode check_command(const std::vector<std::string>& args);
ExitCode components_command(const std::vector<std::string>& args);
ExitCode graph_command(const std::vector<std::string>& args);
ExitCode bench_command(const std::vector<std::string>& args);

}  // namespace canopy::cli
