// Finds component plugin libraries (lib*.so) on the plugin path and registers the
// types they export. The path is the build's plugin folder (next to the running
// executable: ../lib/canopy) followed by the folders in CANOPY_PLUGIN_PATH.
#pragma once

#include <string>
#include <vector>

#include "registry.hpp"

namespace canopy::detail {

// Default plugin folders: CANOPY_PLUGIN_PATH entries, then <exe dir>/../lib/canopy.
std::vector<std::string> default_plugin_path();

// Loads one plugin library into `registry`. Throws std::runtime_error naming the
// file for: dlopen failure (e.g. a missing dependency), no entry point, ABI or
// compiler mismatch, a duplicated type name. Libraries stay loaded for the process.
void load_plugin(const std::string& path, ComponentRegistry& registry);

// Loads every lib*.so in `folders` (missing folders are skipped), in name order.
// Returns the files loaded.
std::vector<std::string> load_plugins(const std::vector<std::string>& folders, ComponentRegistry& registry);

}  // namespace canopy::detail
