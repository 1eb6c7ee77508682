#include "test_support.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "plugin_loader.hpp"

namespace canopy::test {

namespace fs = std::filesystem;

TempDir::TempDir() {
  std::random_device entropy;
  path_ = fs::temp_directory_path() /
          ("canopy-test-" + std::to_string(getpid()) + "-" + std::to_string(entropy()));
  fs::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

std::string TempDir::write(const std::string& name, const std::string& content) const {
  const fs::path file = path_ / name;
  fs::create_directories(file.parent_path());
  std::ofstream(file) << content;
  return file.string();
}

std::string TempDir::read(const std::string& name) const { return read_file((path_ / name).string()); }

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream content;
  content << in.rdbuf();
  return content.str();
}

std::string forest_rig_file() { return CANOPY_FOREST_RIG; }

std::filesystem::path euroc_slice() {
  return std::filesystem::path(CANOPY_SOURCE_DIR) / "../shared/data/euroc_v1_01_micro";
}

std::string graph_fixture(const std::string& name) { return CANOPY_SOURCE_DIR "/tests/graphs/" + name; }

std::string write_rig(const TempDir& dir, const CameraChange& camera, const std::string& name) {
  std::string rig = read_file(forest_rig_file());
  const auto set = [&rig](const std::string& key, const std::string& value) {
    const auto at = rig.find(key + ":");
    if (at == std::string::npos) throw std::runtime_error("the forest rig file has no " + key);
    const auto begin = at + key.size() + 1, end = rig.find_first_of("#\n", begin);
    rig.replace(begin, end - begin, " " + value + "  ");
  };
  set("width", std::to_string(camera.width));
  set("height", std::to_string(camera.height));
  set("focal_px", std::to_string(camera.focal_px));
  set("baseline_m", std::to_string(camera.baseline_m));
  set("rpy_deg", "[0, " + std::to_string(camera.pitch_down_deg) + ", 0]");
  return dir.write(name, rig);
}

const detail::ComponentRegistry& test_registry() {
  static const detail::ComponentRegistry registry = [] {
    detail::ComponentRegistry r;
    detail::load_plugins({CANOPY_PLUGIN_DIR, CANOPY_TEST_PLUGIN_DIR}, r);
    return r;
  }();
  return registry;
}

std::unique_ptr<detail::BuiltGraph> build_test_graph(const TempDir& dir, const std::string& yaml) {
  return detail::build_graph(detail::load_graph(dir.write("graph.yaml", yaml)), test_registry());
}

std::string build_errors(const TempDir& dir, const std::string& yaml) {
  try {
    build_test_graph(dir, yaml);
  } catch (const detail::ValidationError& e) {
    return e.what();
  }
  return "";
}

int isolate_dds_domain() {
  const int domain = 100 + static_cast<int>(getpid() % 120);
  setenv("ROS_DOMAIN_ID", std::to_string(domain).c_str(), 1);
  return domain;
}

namespace {

ProcessResult run_process(const std::string& program, const std::vector<std::string>& args,
                          const std::vector<std::pair<std::string, std::string>>& env,
                          double interrupt_after_s, double timeout_s,
                          const std::function<void(int pid)>& probe, double probe_after_s) {
  isolate_dds_domain();
  TempDir io;
  const std::string out_path = (io.path() / "out").string();
  const std::string err_path = (io.path() / "err").string();
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    const int out = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(out, 1);
    dup2(err, 2);
    for (const auto& [name, value] : env) setenv(name.c_str(), value.c_str(), 1);
    if (chdir(CANOPY_SOURCE_DIR) != 0) _exit(126);
    std::vector<char*> argv;
    std::string binary = program;
    argv.push_back(binary.data());
    std::vector<std::string> copies(args);
    for (auto& a : copies) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(binary.c_str(), argv.data());
    _exit(127);
  }
  ProcessResult result;
  bool interrupted = false;
  bool probed = !probe;
  std::chrono::steady_clock::time_point interrupted_at;
  int status = 0;
  for (;;) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (done == pid) break;
    if (!probed && elapsed >= probe_after_s) {
      probe(pid);
      probed = true;
    }
    if (!interrupted && interrupt_after_s >= 0 && elapsed >= interrupt_after_s) {
      kill(pid, SIGINT);
      interrupted = true;
      interrupted_at = std::chrono::steady_clock::now();
    }
    if (elapsed > timeout_s) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      result.err = "test harness: canopy did not exit within " + std::to_string(timeout_s) + " s\n";
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  const auto end = std::chrono::steady_clock::now();
  result.seconds = std::chrono::duration<double>(end - start).count();
  if (interrupted) result.seconds_after_signal = std::chrono::duration<double>(end - interrupted_at).count();
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.out = read_file(out_path);
  result.err += read_file(err_path);
  return result;
}

}  // namespace

ProcessResult run_canopy(const std::vector<std::string>& args, double interrupt_after_s, double timeout_s,
                         const std::function<void(int pid)>& probe, double probe_after_s) {
  return run_process(CANOPY_BINARY, args, {{"CANOPY_PLUGIN_PATH", CANOPY_TEST_PLUGIN_DIR}}, interrupt_after_s,
                     timeout_s, probe, probe_after_s);
}

ProcessResult run_program(const std::string& binary, const std::vector<std::string>& args,
                          const std::vector<std::pair<std::string, std::string>>& env, double timeout_s) {
  return run_process(binary, args, env, -1, timeout_s, {}, 0);
}

}  // namespace canopy::test
