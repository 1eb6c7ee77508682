// A small, strict command-line parser for the `canopy` subcommands: each declares
// its options; anything else is a usage error that lists what is valid.
#pragma once

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace canopy::cli {

enum class ExitCode : int {
  ok = 0,
  runtime_failure = 1,
  usage = 2,
  invalid_graph = 3,  // validation or plugin loading failed; nothing ran
};

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct OptionSpec {
  std::string name;  // "--set"
  bool takes_value;
  bool repeatable;
  std::string help;
};

struct ParsedArgs {
  std::vector<std::string> positional;
  std::map<std::string, std::vector<std::string>> values;  // option -> values ("" for flags)
  bool has(const std::string& option) const { return values.contains(option); }
  std::optional<std::string> value(const std::string& option) const;
  std::vector<std::string> all(const std::string& option) const;
};

// Throws UsageError for unknown options, missing values and repeated single options.
ParsedArgs parse_args(const std::vector<std::string>& args, const std::vector<OptionSpec>& options);

std::string format_options(const std::vector<OptionSpec>& options);

}  // namespace canopy::cli
