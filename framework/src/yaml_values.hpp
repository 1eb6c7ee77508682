// Conversion of YAML nodes to typed parameter values, and source locations of nodes.
#pragma once

#include <optional>
#include <string>

#include <yaml-cpp/yaml.h>

#include "canopy/params.hpp"
#include "diagnostics.hpp"

namespace canopy::detail {

// The node's value as `type`, or nullopt with the reason in `why`. Integers are
// accepted where a double is expected, never the reverse.
std::optional<ParamValue> param_value_from_yaml(const YAML::Node& node, ParamType type, std::string* why);

SourceLocation location_of(const YAML::Node& node, const std::string& file);

// A short, single-line rendering of a node for messages ("abc", "[1, 2]", "{...}").
std::string yaml_excerpt(const YAML::Node& node);

}  // namespace canopy::detail
