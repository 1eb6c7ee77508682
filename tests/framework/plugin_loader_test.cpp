#include "plugin_loader.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "canopy/framework_digest.hpp"
#include "test_support.hpp"

namespace canopy::detail {
namespace {

using ::testing::HasSubstr;

std::string load_error(const std::string& path, ComponentRegistry& registry) {
  try {
    load_plugin(path, registry);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(PluginLoader, LoadsTheBuildsPlugins) {
  ComponentRegistry registry;
  const auto loaded = load_plugins({CANOPY_PLUGIN_DIR, "/nonexistent/folder"}, registry);
  ASSERT_FALSE(loaded.empty());
  ASSERT_NE(registry.find("example.signal"), nullptr);
  EXPECT_THAT(registry.find("example.signal")->origin, HasSubstr("libcanopy_example.so"));
}

TEST(PluginLoader, MissingFile) {
  ComponentRegistry registry;
  EXPECT_THAT(load_error("/nonexistent/libx.so", registry),
              HasSubstr("cannot load plugin /nonexistent/libx.so: "));
}

TEST(PluginLoader, NotAnElfLibrary) {
  test::TempDir dir;
  ComponentRegistry registry;
  const auto path = dir.write("libgarbage.so", "not a library");
  EXPECT_THAT(load_error(path, registry), HasSubstr("cannot load plugin " + path));
}

TEST(PluginLoader, LibraryWithoutEntryPoint) {
  ComponentRegistry registry;
  const std::string path = std::string(CANOPY_BAD_PLUGIN_DIR) + "/no-entry/libcanopy_not_a_plugin.so";
  EXPECT_THAT(load_error(path, registry),
              HasSubstr(path + " is not a Canopy plugin: it has no symbol canopy_plugin_entry"));
}

TEST(PluginLoader, AbiMismatch) {
  ComponentRegistry registry;
  const std::string path = std::string(CANOPY_BAD_PLUGIN_DIR) + "/wrong-abi/libcanopy_wrong_abi_plugin.so";
  EXPECT_THAT(load_error(path, registry),
              HasSubstr("plugin " + path + " was built for Canopy plugin ABI 102, this host has ABI 2"));
}

TEST(PluginLoader, BuiltAgainstOtherFrameworkHeaders) {
  ComponentRegistry registry;
  const std::string path = std::string(CANOPY_BAD_PLUGIN_DIR) + "/stale/libcanopy_stale_plugin.so";
  EXPECT_THAT(load_error(path, registry),
              HasSubstr("plugin " + path +
                        " was built against other Canopy framework headers (digest "
                        "0123456789abcdef, this host " +
                        std::string(kFrameworkDigest) + ")"));
}

TEST(PluginLoader, DuplicateTypeNamesBothFiles) {
  test::TempDir dir;
  const auto copy = dir.path() / "libcanopy_example_copy.so";
  std::filesystem::copy_file(std::string(CANOPY_PLUGIN_DIR) + "/libcanopy_example.so", copy);
  ComponentRegistry registry;
  load_plugin(std::string(CANOPY_PLUGIN_DIR) + "/libcanopy_example.so", registry);
  const auto error = load_error(copy.string(), registry);
  EXPECT_THAT(error, HasSubstr("is registered twice: by "));
  EXPECT_THAT(error, HasSubstr("libcanopy_example.so and by " + copy.string()));
}

}  // namespace
}  // namespace canopy::detail
