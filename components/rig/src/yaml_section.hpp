// Reading the rig's YAML files (rig files, EuRoC sensor.yaml) key by key: every error
// names file:line:column and the dotted key, and says what would be valid.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <set>
#include <string>
#include <vector>

namespace canopy::rig {

// The file's root node; throws std::runtime_error "PATH: cannot_open" when it cannot be
// read, "PATH:LINE:COLUMN: not valid YAML: …" when it does not parse.
YAML::Node load_yaml(const std::string& path, const std::string& cannot_open);

// A map node of a file, read key by key; keys nobody read can be reported as unknown.
class Section {
 public:
  Section(std::string file, YAML::Node node, std::string prefix);

  Section section(const std::string& key);
  double number(const std::string& key, double lo, double hi);
  int integer(const std::string& key, int lo, int hi);
  std::string text(const std::string& key);
  // A list of exactly `count` finite numbers.
  std::vector<double> numbers(const std::string& key, std::size_t count);
  // Three finite numbers within ±bound.
  Eigen::Vector3d vector3(const std::string& key, double bound);
  // Throws for the first key of this map that no reader asked for.
  void no_unknown_keys() const;
  // Throws "FILE:LINE:COLUMN: KEY: what" for the value of `key` (read before).
  [[noreturn]] void fail_at(const std::string& key, const std::string& what) const;

 private:
  YAML::Node required(const std::string& key);
  std::string dotted(const std::string& key) const;
  [[noreturn]] void fail(const YAML::Node& at, const std::string& key, const std::string& what) const;

  std::string file_;
  YAML::Node node_;
  std::string prefix_;
  std::set<std::string> read_;
};

}  // namespace canopy::rig
