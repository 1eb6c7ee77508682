// `canopy`: the host. Loads component plugins, reads YAML graphs, runs them.
#include <iomanip>
#include <iostream>

#include "commands.hpp"

namespace {

void print_usage(std::ostream& out) {
  out << "usage: canopy COMMAND [ARGS] [--help]\n\ncommands:\n";
  for (const auto& c : canopy::cli::commands()) {
    out << "  " << std::left << std::setw(12) << c.name << c.summary << '\n';
  }
  out << "\nexit codes: 0 ok, 1 runtime failure, 2 usage error, 3 invalid graph or plugin,\n"
         "128+N stopped by signal N (130 = SIGINT, 143 = SIGTERM)\n";
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    print_usage(args.empty() ? std::cerr : std::cout);
    return args.empty() ? static_cast<int>(canopy::cli::ExitCode::usage) : 0;
  }
  for (const auto& command : canopy::cli::commands()) {
    if (command.name == args[0]) {
      return static_cast<int>(command.run({args.begin() + 1, args.end()}));
    }
  }
  std::cerr << "canopy: unknown command '" << args[0] << "'\n";
  print_usage(std::cerr);
  return static_cast<int>(canopy::cli::ExitCode::usage);
}
