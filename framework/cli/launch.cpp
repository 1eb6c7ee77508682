// `canopy launch GRAPH`: one `canopy run GRAPH --process NAME` per process of the
// graph; topics that cross processes go over DDS. Output lines are prefixed with
// the process name; Ctrl-C stops all; when one process ends, the others are
// stopped too, and the exit status says which process failed.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <thread>

#include "cli_common.hpp"
#include "commands.hpp"
#include "signals.hpp"

namespace canopy::cli {

namespace {

struct Child {
  std::string process;
  pid_t pid = -1;
  std::optional<int> exit_code;  // 128+N when killed by signal N
  std::vector<std::thread> pumps;
};

std::mutex g_output_mutex;

// Copies `fd` to `out` line by line, each line prefixed.
void pump(int fd, std::ostream& out, const std::string& prefix) {
  std::string pending;
  char buffer[4096];
  for (;;) {
    const ssize_t n = read(fd, buffer, sizeof buffer);
    if (n <= 0) break;
    pending.append(buffer, static_cast<std::size_t>(n));
    for (auto newline = pending.find('\n'); newline != std::string::npos; newline = pending.find('\n')) {
      const std::lock_guard lock(g_output_mutex);
      out << prefix << pending.substr(0, newline + 1) << std::flush;
      pending.erase(0, newline + 1);
    }
  }
  if (!pending.empty()) {
    const std::lock_guard lock(g_output_mutex);
    out << prefix << pending << '\n' << std::flush;
  }
  close(fd);
}

void say(const std::string& line) {
  const std::lock_guard lock(g_output_mutex);
  std::cerr << "[launch] " << line << '\n' << std::flush;
}

Child spawn(const std::string& process, const std::vector<std::string>& args) {
  int out[2], err[2];
  if (pipe(out) != 0 || pipe(err) != 0)
    throw std::runtime_error("cannot create pipes for process " + process);
  const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("cannot fork process " + process);
  if (pid == 0) {
    setpgid(0, 0);  // Ctrl-C reaches the launcher only; it forwards the stop
    sigset_t none;
    sigemptyset(&none);
    pthread_sigmask(SIG_SETMASK, &none, nullptr);
    dup2(out[1], 1);
    dup2(err[1], 2);
    close(out[0]);
    close(err[0]);
    std::vector<std::string> argv_strings = {self, "run"};
    argv_strings.insert(argv_strings.end(), args.begin(), args.end());
    argv_strings.insert(argv_strings.end(), {"--process", process});
    std::vector<char*> argv;
    for (auto& a : argv_strings) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(self.c_str(), argv.data());
    _exit(127);
  }
  close(out[1]);
  close(err[1]);
  Child child{process, pid, std::nullopt, {}};
  const std::string prefix = "[" + process + "] ";
  child.pumps.emplace_back(pump, out[0], std::ref(std::cout), prefix);
  child.pumps.emplace_back(pump, err[0], std::ref(std::cerr), prefix);
  return child;
}

}  // namespace

ExitCode launch_command(const std::vector<std::string>& raw) {
  const std::vector<OptionSpec> options = {
      kSet,
      {"--duration", true, false, "stop every process after this many seconds of graph time"},
      kPluginPath,
      kHelp};
  static detail::StopControl stop;
  return guarded(raw.empty() ? "launch" : raw.front(), [&] {
    const auto args = parse_args(raw, options);
    if (wants_help(args, "canopy launch GRAPH [--set INSTANCE.PARAM=VALUE]... [--duration S]", options)) {
      return ExitCode::ok;
    }
    // The whole graph is checked here, once, before any process starts.
    const auto registry = load_registry(args);
    const auto graph = load_and_build(args, registry);
    const auto processes = graph->spec.processes();
    if (processes.size() > 1 && graph->spec.executor == detail::ExecutorKind::lockstep) {
      detail::Diagnostics d;
      d.error(graph->spec.executor_where,
              "executor: lockstep cannot span processes (" + std::to_string(processes.size()) +
                  " processes in this graph)",
              "use `canopy run` to run it in one process, or executor: threaded");
      throw detail::ValidationError(d);
    }
    if (processes.size() > 1 && graph->spec.clock == detail::ClockKind::sim) {
      detail::Diagnostics d;
      d.error(graph->spec.clock_where,
              "clock: sim cannot span processes yet (sim time is not shared over DDS)",
              "use clock: system for multi-process graphs, or `canopy run` for one process");
      throw detail::ValidationError(d);
    }
    handle_stop_signals(stop);
    std::vector<std::string> child_args(raw.begin(), raw.end());
    std::vector<Child> children;
    for (const auto& process : processes) {
      children.push_back(spawn(process, child_args));
      say("started process '" + process + "' (pid " + std::to_string(children.back().pid) + ")");
    }
    std::optional<std::string> first_failure;
    int failure_code = 0;
    bool stopping = false;
    auto stop_all = [&](const std::string& why) {
      if (stopping) return;
      stopping = true;
      say(why + "; stopping the other processes");
      for (auto& c : children) {
        if (!c.exit_code) kill(c.pid, SIGINT);
      }
    };
    auto stop_requested_at = std::chrono::steady_clock::time_point::max();
    while (std::any_of(children.begin(), children.end(), [](const Child& c) { return !c.exit_code; })) {
      if (stop.requested() && !stopping) {
        stop_all(stop.reason());
        stop_requested_at = std::chrono::steady_clock::now();
      }
      for (auto& c : children) {
        if (c.exit_code) continue;
        int status = 0;
        if (waitpid(c.pid, &status, WNOHANG) != c.pid) continue;
        c.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        const bool expected = stopping && (*c.exit_code == 0 || *c.exit_code == 128 + SIGINT);
        say("process '" + c.process + "' exited with code " + std::to_string(*c.exit_code));
        if (*c.exit_code != 0 && !expected && !first_failure) {
          first_failure = c.process;
          failure_code = *c.exit_code;
        }
        if (!stopping) {
          stop_all("process '" + c.process + "' ended");
          stop_requested_at = std::chrono::steady_clock::now();
        }
      }
      if (std::chrono::steady_clock::now() - stop_requested_at > std::chrono::seconds(5)) {
        for (auto& c : children) {
          if (!c.exit_code) {
            say("process '" + c.process + "' did not stop within 5 s: killing it");
            kill(c.pid, SIGKILL);
          }
        }
        stop_requested_at = std::chrono::steady_clock::time_point::max();
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    for (auto& c : children) {
      for (auto& t : c.pumps) t.join();
    }
    if (first_failure) {
      say("failed: process '" + *first_failure + "' exited with code " + std::to_string(failure_code));
      return ExitCode::runtime_failure;
    }
    if (stop.ending() == detail::Ending::signalled && stop.requested()) {
      return static_cast<ExitCode>(128 + received_signal());
    }
    return ExitCode::ok;
  });
}

}  // namespace canopy::cli
