// Errors about user input (graph files, parameters, command lines), each with where
// it was found and what would be valid. Validation collects them all before failing.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace canopy::detail {

struct SourceLocation {
  std::string file;         // or a pseudo-source such as "--set"
  int line = 0;             // 1-based; 0 = unknown
  int column = 0;           // 1-based; 0 = unknown
  std::string str() const;  // "file:line:column"
};

struct Diagnostic {
  SourceLocation where;
  std::string message;
  std::string hint;  // what would be valid; may be empty
};

class Diagnostics {
 public:
  void error(SourceLocation where, std::string message, std::string hint = {});
  bool ok() const { return errors_.empty(); }
  const std::vector<Diagnostic>& errors() const { return errors_; }
  void append(const Diagnostics& other);
  // One "file:line:col: error: message" line per error, each hint indented below.
  std::string format() const;

 private:
  std::vector<Diagnostic> errors_;
};

class ValidationError : public std::runtime_error {
 public:
  explicit ValidationError(Diagnostics diagnostics);
  const Diagnostics& diagnostics() const { return diagnostics_; }

 private:
  Diagnostics diagnostics_;
};

// `candidates` ordered by edit distance to `wanted`, nearest first (stable for ties).
std::vector<std::string> nearest_first(std::string_view wanted, std::vector<std::string> candidates);
// "a, b, c" (nearest first when `wanted` is given).
std::string join_candidates(std::string_view wanted, std::vector<std::string> candidates);

}  // namespace canopy::detail
