#include "command_line.hpp"

#include <algorithm>
#include <iomanip>
#include <sstream>

#include "diagnostics.hpp"

namespace canopy::cli {

std::optional<std::string> ParsedArgs::value(const std::string& option) const {
  const auto it = values.find(option);
  if (it == values.end() || it->second.empty()) return std::nullopt;
  return it->second.back();
}

std::vector<std::string> ParsedArgs::all(const std::string& option) const {
  const auto it = values.find(option);
  return it == values.end() ? std::vector<std::string>{} : it->second;
}

ParsedArgs parse_args(const std::vector<std::string>& args, const std::vector<OptionSpec>& options) {
  ParsedArgs parsed;
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string arg = args[i];
    if (!arg.starts_with("--")) {
      parsed.positional.push_back(arg);
      continue;
    }
    std::optional<std::string> inline_value;
    if (const auto eq = arg.find('='); eq != std::string::npos && !arg.starts_with("--set")) {
      inline_value = arg.substr(eq + 1);
      arg = arg.substr(0, eq);
    }
    const auto spec =
        std::find_if(options.begin(), options.end(), [&](const OptionSpec& o) { return o.name == arg; });
    if (spec == options.end()) {
      std::vector<std::string> names;
      for (const auto& o : options) names.push_back(o.name);
      throw UsageError("unknown option '" + arg + "'; valid options: " + detail::join_candidates(arg, names));
    }
    if (parsed.has(arg) && !spec->repeatable) throw UsageError("option " + arg + " given twice");
    std::string value;
    if (spec->takes_value) {
      if (inline_value) {
        value = *inline_value;
      } else if (i + 1 < args.size()) {
        value = args[++i];
      } else {
        throw UsageError("option " + arg + " needs a value");
      }
    }
    parsed.values[arg].push_back(value);
  }
  return parsed;
}

std::string format_options(const std::vector<OptionSpec>& options) {
  std::ostringstream out;
  for (const auto& o : options) {
    const std::string name = o.name + (o.takes_value ? " VALUE" : "");
    out << "  " << std::left << std::setw(26) << name << o.help << '\n';
  }
  return out.str();
}

}  // namespace canopy::cli
