// The process-wide log output: one line at a time to stderr, filtered by the level
// in CANOPY_LOG_LEVEL (debug | info | warn | error; default info).
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

#include "canopy/logger.hpp"
#include "canopy/time.hpp"

namespace canopy::detail {

void write_log_line(LogLevel level, std::string_view source, std::optional<Time> time, std::string_view text);
bool log_enabled(LogLevel level);
// Whether a count of dropped things that went from `before` to `after` deserves a log
// line: the first three, then one per hundred more (a flood of bad input must not
// become a flood of log lines).
bool worth_a_log_line(std::uint64_t before, std::uint64_t after);

// A LogSink for framework code that is not a component ("host", "executor", ...).
class NamedLogSink : public LogSink {
 public:
  explicit NamedLogSink(std::string_view name) : name_(name) {}
  void write(LogLevel level, std::string_view line) const override {
    write_log_line(level, name_, std::nullopt, line);
  }

 private:
  std::string_view name_;
};

}  // namespace canopy::detail
