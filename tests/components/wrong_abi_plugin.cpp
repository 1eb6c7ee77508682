// A library that claims a plugin ABI the host does not have.
#include "canopy/plugin_abi.hpp"

extern "C" __attribute__((visibility("default"))) const canopy::detail::PluginInfo* canopy_plugin_entry() {
  static const std::vector<canopy::detail::ComponentFactoryEntry> none;
  static const canopy::detail::PluginInfo info{canopy::detail::kPluginAbiVersion + 100, __VERSION__, "",
                                               &none};
  return &info;
}
