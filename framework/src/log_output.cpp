#include "log_output.hpp"

#include <cstdlib>
#include <cstring>
#include <iostream>
#include <mutex>
#include <string>

namespace canopy::detail {

namespace {

LogLevel threshold_from_environment() {
  const char* level = std::getenv("CANOPY_LOG_LEVEL");
  if (level == nullptr) return LogLevel::info;
  if (std::strcmp(level, "debug") == 0) return LogLevel::debug;
  if (std::strcmp(level, "warn") == 0) return LogLevel::warn;
  if (std::strcmp(level, "error") == 0) return LogLevel::error;
  return LogLevel::info;
}

const char* level_name(LogLevel level) {
  switch (level) {
    case LogLevel::debug:
      return "debug";
    case LogLevel::info:
      return "info";
    case LogLevel::warn:
      return "warn";
    case LogLevel::error:
      return "error";
  }
  return "?";
}

}  // namespace

bool worth_a_log_line(std::uint64_t before, std::uint64_t after) {
  return before < 3 || after / 100 != before / 100;
}

bool log_enabled(LogLevel level) {
  static const LogLevel threshold = threshold_from_environment();
  return level >= threshold;
}

void write_log_line(LogLevel level, std::string_view source, std::optional<Time> time,
                    std::string_view text) {
  if (!log_enabled(level)) return;
  std::string line;
  line.reserve(text.size() + source.size() + 32);
  line += '[';
  if (time) line += to_string(*time) + ' ';
  line += level_name(level);
  line += "] ";
  line += source;
  line += ": ";
  line += text;
  line += '\n';
  static std::mutex output_mutex;
  const std::lock_guard lock(output_mutex);
  std::cerr << line << std::flush;
}

}  // namespace canopy::detail
