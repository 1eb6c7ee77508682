#include "yaml_section.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace canopy::rig {

YAML::Node load_yaml(const std::string& path, const std::string& cannot_open) {
  if (!std::ifstream(path)) throw std::runtime_error(path + ": " + cannot_open);
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) + ":" +
                             std::to_string(e.mark.column + 1) + ": not valid YAML: " + e.msg);
  }
}

Section::Section(std::string file, YAML::Node node, std::string prefix)
    : file_(std::move(file)), node_(std::move(node)), prefix_(std::move(prefix)) {
  if (!node_.IsMap()) fail(node_, prefix_.empty() ? "the file" : prefix_, "must be a map of keys");
}

Section Section::section(const std::string& key) { return Section(file_, required(key), dotted(key)); }

double Section::number(const std::string& key, double lo, double hi) {
  const YAML::Node n = required(key);
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(n, dotted(key), "must be a number");
  }
  if (!std::isfinite(v) || v < lo || v > hi) {
    std::ostringstream range;
    range << "must be in [" << lo << ", " << hi << "], got " << n.Scalar();
    fail(n, dotted(key), range.str());
  }
  return v;
}

int Section::integer(const std::string& key, int lo, int hi) {
  const YAML::Node n = required(key);
  const double v = number(key, lo, hi);
  if (v != std::floor(v)) fail(n, dotted(key), "must be a whole number, got " + n.Scalar());
  return static_cast<int>(v);
}

std::string Section::text(const std::string& key) {
  const YAML::Node n = required(key);
  if (!n.IsScalar()) fail(n, dotted(key), "must be text");
  return n.Scalar();
}

std::vector<double> Section::numbers(const std::string& key, std::size_t count) {
  const YAML::Node n = required(key);
  if (!n.IsSequence() || n.size() != count) {
    std::string like = "[";
    for (std::size_t i = 0; i < count; ++i) like += i == 0 ? "0" : ", 0";
    fail(n, dotted(key),
         "must be a list of " + std::to_string(count) + " numbers, like " + like + "]" +
             (n.IsSequence() ? ", got " + std::to_string(n.size()) : ""));
  }
  std::vector<double> values(count);
  for (std::size_t i = 0; i < count; ++i) {
    try {
      values[i] = n[i].as<double>();
    } catch (const YAML::Exception&) {
      fail(n[i], dotted(key) + "[" + std::to_string(i) + "]", "must be a number");
    }
    if (!std::isfinite(values[i])) fail(n[i], dotted(key) + "[" + std::to_string(i) + "]", "must be finite");
  }
  return values;
}

Eigen::Vector3d Section::vector3(const std::string& key, double bound) {
  const std::vector<double> v = numbers(key, 3);
  for (std::size_t i = 0; i < 3; ++i) {
    if (std::abs(v[i]) > bound) {
      std::ostringstream what;
      what << "must be within ±" << bound << ", got " << v[i];
      fail(node_[key][i], dotted(key) + "[" + std::to_string(i) + "]", what.str());
    }
  }
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

void Section::no_unknown_keys() const {
  for (const auto& entry : node_) {
    const std::string key = entry.first.Scalar();
    if (!read_.contains(key)) {
      std::string known;
      for (const auto& k : read_) known += (known.empty() ? "" : ", ") + k;
      fail(entry.first, dotted(key), "unknown key (valid here: " + known + ")");
    }
  }
}

void Section::fail_at(const std::string& key, const std::string& what) const {
  fail(node_[key], dotted(key), what);
}

YAML::Node Section::required(const std::string& key) {
  read_.insert(key);
  const YAML::Node n = node_[key];
  if (!n.IsDefined() || n.IsNull()) fail(node_, dotted(key), "missing");
  return n;
}

std::string Section::dotted(const std::string& key) const {
  return prefix_.empty() ? key : prefix_ + "." + key;
}

void Section::fail(const YAML::Node& at, const std::string& key, const std::string& what) const {
  const YAML::Mark mark = at.Mark();
  throw std::runtime_error(file_ + ":" + std::to_string(mark.line + 1) + ":" +
                           std::to_string(mark.column + 1) + ": " + key + ": " + what);
}

}  // namespace canopy::rig
