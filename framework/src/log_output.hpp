// The process-wide log output: one line at a time to stderr, filtered by the level
// in CANOPY_LOG_LEVEL (debug | info | warn | error; default info).
#pragma once

#include <optional>
#include <string_view>

#include "canopy/logger.hpp"
#include "canopy/time.hpp"

namespace canopy::detail {

void write_log_line(LogLevel level, std::string_view source, std::optional<Time> time, std::string_view text);
bool log_enabled(LogLevel level);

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
