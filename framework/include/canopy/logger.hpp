// The logger a component gets from its Context: every line carries the clock's time,
// the level and the instance name, and lines from concurrent components never interleave.
#pragma once

#include <cstdint>
#include <sstream>
#include <string>
#include <string_view>

namespace canopy {

enum class LogLevel { debug, info, warn, error };

class LogSink {
 public:
  virtual ~LogSink() = default;
  virtual void write(LogLevel level, std::string_view line) const = 0;
};

// Whether the n-th occurrence (from 1) of a repeated problem gets a log line: the first
// three and every hundredth, so a flood stays visible without drowning the log.
constexpr bool log_this_occurrence(std::uint64_t n) { return n <= 3 || n % 100 == 0; }

class Logger {
 public:
  // Does NOT take ownership of `sink`, which must outlive the logger.
  explicit Logger(const LogSink* sink) : sink_(sink) {}

  template <class... Args>
  void debug(const Args&... args) const {
    emit(LogLevel::debug, args...);
  }
  template <class... Args>
  void info(const Args&... args) const {
    emit(LogLevel::info, args...);
  }
  template <class... Args>
  void warn(const Args&... args) const {
    emit(LogLevel::warn, args...);
  }
  template <class... Args>
  void error(const Args&... args) const {
    emit(LogLevel::error, args...);
  }

 private:
  template <class... Args>
  void emit(LogLevel level, const Args&... args) const {
    std::ostringstream line;
    (line << ... << args);
    sink_->write(level, line.str());
  }

  const LogSink* sink_;
};

}  // namespace canopy
