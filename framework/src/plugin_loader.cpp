#include "plugin_loader.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "canopy/framework_digest.hpp"
#include "canopy/plugin_abi.hpp"

namespace canopy::detail {

namespace fs = std::filesystem;

std::vector<std::string> default_plugin_path() {
  std::vector<std::string> folders;
  if (const char* env = std::getenv("CANOPY_PLUGIN_PATH")) {
    std::stringstream list(env);
    for (std::string folder; std::getline(list, folder, ':');) {
      if (!folder.empty()) folders.push_back(folder);
    }
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) folders.push_back((exe.parent_path() / ".." / "lib" / "canopy").lexically_normal().string());
  return folders;
}

void load_plugin(const std::string& path, ComponentRegistry& registry) {
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    throw std::runtime_error("cannot load plugin " + path + ": " + dlerror());
  }
  auto entry = reinterpret_cast<CanopyPluginEntryFn>(dlsym(handle, kCanopyPluginEntrySymbol));
  if (entry == nullptr) {
    dlclose(handle);
    throw std::runtime_error(path + " is not a Canopy plugin: it has no symbol " +
                             std::string(kCanopyPluginEntrySymbol) +
                             " (build it with canopy_add_plugin in CMake)");
  }
  const PluginInfo* info = entry();
  if (info == nullptr || info->abi_version != kPluginAbiVersion) {
    const auto found = info == nullptr ? 0u : info->abi_version;
    dlclose(handle);
    throw std::runtime_error("plugin " + path + " was built for Canopy plugin ABI " + std::to_string(found) +
                             ", this host has ABI " + std::to_string(kPluginAbiVersion) +
                             ": rebuild the plugin");
  }
  if (std::string(info->compiler) != __VERSION__) {
    const std::string compiler = info->compiler;
    dlclose(handle);
    throw std::runtime_error("plugin " + path + " was built with compiler " + compiler + ", this host with " +
                             __VERSION__ + ": rebuild the plugin");
  }
  const std::string digest = info->framework_digest != nullptr ? info->framework_digest : "";
  if (digest != kFrameworkDigest) {
    dlclose(handle);
    throw std::runtime_error("plugin " + path + " was built against other Canopy framework headers (digest " +
                             digest + ", this host " + kFrameworkDigest +
                             "): a stale or half-finished build; rebuild it (tools/build)");
  }
  for (const auto& factory : *info->factories) registry.add(factory, path);
}

std::vector<std::string> load_plugins(const std::vector<std::string>& folders, ComponentRegistry& registry) {
  std::vector<std::string> loaded;
  for (const auto& folder : folders) {
    std::error_code ec;
    if (!fs::is_directory(folder, ec)) continue;
    std::vector<std::string> files;
    for (const auto& item : fs::directory_iterator(folder)) {
      const std::string name = item.path().filename().string();
      if (item.is_regular_file() && name.starts_with("lib") && item.path().extension() == ".so") {
        files.push_back(item.path().string());
      }
    }
    std::sort(files.begin(), files.end());
    for (const auto& file : files) {
      if (std::find(loaded.begin(), loaded.end(), file) != loaded.end()) continue;
      load_plugin(file, registry);
      loaded.push_back(file);
    }
  }
  return loaded;
}

}  // namespace canopy::detail
