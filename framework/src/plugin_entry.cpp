// Compiled into every plugin library by canopy_add_plugin: the plugin's list of
// factories (filled by CANOPY_REGISTER_COMPONENT) and its one exported entry point.
#include "canopy/framework_digest.hpp"
#include "canopy/plugin_abi.hpp"

namespace canopy::detail {

std::vector<ComponentFactoryEntry>& plugin_factories() {
  static std::vector<ComponentFactoryEntry> factories;
  return factories;
}

}  // namespace canopy::detail

extern "C" __attribute__((visibility("default"))) const canopy::detail::PluginInfo* canopy_plugin_entry() {
  static const canopy::detail::PluginInfo info{canopy::detail::kPluginAbiVersion, __VERSION__,
                                               canopy::detail::kFrameworkDigest,
                                               &canopy::detail::plugin_factories()};
  return &info;
}
