// A library built against other framework headers than the host's (as a plugin left
// from an older build, or a half-finished one, would be): its digest differs.
#include "canopy/plugin_abi.hpp"

extern "C" __attribute__((visibility("default"))) const canopy::detail::PluginInfo* canopy_plugin_entry() {
  static const std::vector<canopy::detail::ComponentFactoryEntry> none;
  static const canopy::detail::PluginInfo info{canopy::detail::kPluginAbiVersion, __VERSION__,
                                               "0123456789abcdef", &none};
  return &info;
}
