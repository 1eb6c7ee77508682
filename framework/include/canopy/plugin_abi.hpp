// The one exported entry point of a plugin library, and its ABI check. The host
// refuses a library whose abi_version, compiler or framework digest (of the headers it
// was compiled against, framework_digest.hpp) differs from its own, since component
// classes cross the boundary as C++ objects.
#pragma once

#include <cstdint>
#include <vector>

#include "canopy/component.hpp"

namespace canopy::detail {

// Bump whenever PluginInfo changes; any other header change shows in the digest.
inline constexpr std::uint32_t kPluginAbiVersion = 2;

struct PluginInfo {
  std::uint32_t abi_version;
  const char* compiler;          // __VERSION__ of the compiler that built the plugin
  const char* framework_digest;  // kFrameworkDigest of the headers it was built against
  const std::vector<ComponentFactoryEntry>* factories;
};

}  // namespace canopy::detail

extern "C" {
using CanopyPluginEntryFn = const canopy::detail::PluginInfo* (*)();
inline constexpr const char* kCanopyPluginEntrySymbol = "canopy_plugin_entry";
}
