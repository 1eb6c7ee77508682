// Helpers shared by Canopy's tests: temporary graph files, the plugin registries
// of the build, running the `canopy` executable and capturing what it prints.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "graph_builder.hpp"
#include "registry.hpp"

// Rig files as string literals, to splice into raw-string graphs: R"(rig: )" CANOPY_SMALL_RIG R"(".
#define CANOPY_FOREST_RIG CANOPY_SOURCE_DIR "/configs/rigs/forest_stereo.yaml"
#define CANOPY_SMALL_RIG CANOPY_SOURCE_DIR "/tests/graphs/rigs/small_stereo.yaml"  // 160×120, f = 95 px

namespace canopy::test {

// The top-level settings of a deterministic test run: simulated time, lockstep, as fast
// as the machine goes.
inline constexpr const char* kLockstepSettings = "clock: sim\nexecutor: lockstep\nrealtime_factor: 0\n";

// A shared fixture graph of tests/graphs/ (e.g. "forest_mapping.yaml"), as an absolute
// path for `include:`.
std::string graph_fixture(const std::string& name);

// A fresh folder under the system temp dir, removed when the object dies.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::filesystem::path& path() const { return path_; }
  // Writes `content` to path()/name and returns the full path.
  std::string write(const std::string& name, const std::string& content) const;
  std::string read(const std::string& name) const;

 private:
  std::filesystem::path path_;
};

// Example and test component plugins of this build, loaded once per process.
const detail::ComponentRegistry& test_registry();

// Loads `yaml` (written as dir/graph.yaml) and builds it against test_registry().
std::unique_ptr<detail::BuiltGraph> build_test_graph(const TempDir& dir, const std::string& yaml);
// The ValidationError text that building `yaml` throws, or "" when it builds.
std::string build_errors(const TempDir& dir, const std::string& yaml);

struct ProcessResult {
  int exit_code = -1;  // 128+N when killed by signal N
  std::string out;
  std::string err;
  double seconds = 0;               // start to exit
  double seconds_after_signal = 0;  // SIGINT to exit, when interrupted
};

// Runs build/bin/canopy with `args` from the repository's root (where a user runs the
// graphs of launch/, so relative paths in graphs mean the same), the test plugins on
// CANOPY_PLUGIN_PATH and this test's own DDS domain. `interrupt_after_s` >= 0 sends SIGINT after that many
// seconds; `probe`, when given, is called once with the child's pid after `probe_after_s`.
ProcessResult run_canopy(const std::vector<std::string>& args, double interrupt_after_s = -1,
                         double timeout_s = 60, const std::function<void(int pid)>& probe = {},
                         double probe_after_s = 1.0);

// Runs any program the same way (same DDS domain as run_canopy), with `env` added.
ProcessResult run_program(const std::string& binary, const std::vector<std::string>& args,
                          const std::vector<std::pair<std::string, std::string>>& env, double timeout_s = 60);

// A DDS domain of this test process's own (ROS_DOMAIN_ID), so tests running in
// parallel never see each other's topics. Sets the variable for this process too.
int isolate_dds_domain();

std::string read_file(const std::string& path);

// The EuRoC V1_01 slice of the reference data (../shared/data/euroc_v1_01_micro: mav0/ and
// its ground truths); tests that use it skip when it is absent.
std::filesystem::path euroc_slice();

// The simulated vehicle's rig file, configs/rigs/forest_stereo.yaml (CANOPY_FOREST_RIG).
std::string forest_rig_file();
// A copy of it in `dir` with another camera (the IMU and body unchanged; give every
// field: the forest rig's own values live only in its file); returns its path.
struct CameraChange {
  int width = 0, height = 0;
  double focal_px = 0;
  double pitch_down_deg = 0;
  double baseline_m = 0;
};
std::string write_rig(const TempDir& dir, const CameraChange& camera, const std::string& name = "rig.yaml");

}  // namespace canopy::test
