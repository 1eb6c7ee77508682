// `canopy topic list|echo|hz|pub` — DDS topics on the domain, like `ros2 topic`.
#include <iostream>

#include "cli_common.hpp"
#include "commands.hpp"
#include "dds/topic_tools.hpp"
#include "signals.hpp"

namespace canopy::cli {

namespace {

std::chrono::milliseconds seconds_option(const ParsedArgs& args, const std::string& option, double fallback) {
  double seconds = fallback;
  if (const auto v = args.value(option)) {
    char* end = nullptr;
    seconds = std::strtod(v->c_str(), &end);
    if (end == v->c_str() || *end != '\0' || seconds < 0) throw UsageError(option + " expects seconds >= 0");
  }
  return std::chrono::milliseconds(static_cast<long long>(seconds * 1000));
}

int int_option(const ParsedArgs& args, const std::string& option, int fallback) {
  const auto v = args.value(option);
  if (!v) return fallback;
  char* end = nullptr;
  const long n = std::strtol(v->c_str(), &end, 10);
  if (end == v->c_str() || *end != '\0' || n < 0) throw UsageError(option + " expects an integer >= 0");
  return static_cast<int>(n);
}

const char* kUsage =
    "canopy topic list [--wait S]\n"
    "       canopy topic echo TOPIC [TYPE] [--count N] [--full] [--wait S]\n"
    "       canopy topic hz TOPIC [TYPE] [--window N] [--duration S] [--wait S]\n"
    "       canopy topic pub TOPIC TYPE 'YAML' [--rate HZ] [--count N]\n"
    "TYPE in ROS form: sensor_msgs/msg/Imu (or sensor_msgs/Imu); the domain is ROS_DOMAIN_ID";

}  // namespace

ExitCode topic_command(const std::vector<std::string>& raw) {
  const std::vector<OptionSpec> options = {
      {"--wait", true, false, "list: how long to listen; echo/hz: how long to wait for a publisher (s)"},
      {"--count", true, false, "echo/pub: stop after N messages (0 = until Ctrl-C)"},
      {"--full", false, false, "echo: print long arrays whole"},
      {"--window", true, false, "hz: samples in the moving window (default 100)"},
      {"--duration", true, false, "hz: stop after S seconds"},
      {"--rate", true, false, "pub: messages per second (default 1)"},
      kHelp};
  static detail::StopControl stop;
  return guarded("topic", [&] {
    const auto args = parse_args(raw, options);
    if (wants_help(args, kUsage, options)) return ExitCode::ok;
    if (args.positional.empty()) throw UsageError("expected list, echo, hz or pub");
    const std::string verb = args.positional[0];
    const std::vector<std::string> rest(args.positional.begin() + 1, args.positional.end());
    handle_stop_signals(stop);
    if (verb == "list") {
      if (!rest.empty()) throw UsageError("topic list takes no arguments");
      for (const auto& t : detail::discover_topics(seconds_option(args, "--wait", 2.0), stop)) {
        std::cout << t.topic << " [" << t.type << "] " << t.publishers << " publisher"
                  << (t.publishers == 1 ? "" : "s") << ", " << t.subscribers << " subscriber"
                  << (t.subscribers == 1 ? "" : "s") << '\n';
      }
    } else if (verb == "echo" || verb == "hz") {
      if (rest.empty() || rest.size() > 2) throw UsageError("topic " + verb + " expects TOPIC [TYPE]");
      const std::optional<std::string> type = rest.size() == 2 ? std::optional(rest[1]) : std::nullopt;
      if (verb == "echo") {
        detail::echo_topic({rest[0], type, int_option(args, "--count", 0), args.has("--full") ? 0u : 32u,
                            seconds_option(args, "--wait", 5.0)},
                           std::cout, stop);
      } else {
        detail::HzOptions hz{rest[0], type, std::max(1, int_option(args, "--window", 100)),
                             seconds_option(args, "--wait", 5.0), std::nullopt};
        if (args.has("--duration")) hz.duration = seconds_option(args, "--duration", 0);
        detail::hz_topic(hz, std::cout, stop);
      }
    } else if (verb == "pub") {
      if (rest.size() != 3) throw UsageError("topic pub expects TOPIC TYPE 'YAML'");
      double rate = 1.0;
      if (const auto r = args.value("--rate")) {
        char* end = nullptr;
        rate = std::strtod(r->c_str(), &end);
        if (end == r->c_str() || *end != '\0' || !(rate > 0)) throw UsageError("--rate expects a rate > 0");
      }
      detail::pub_topic({rest[0], rest[1], rest[2], rate, int_option(args, "--count", 0)}, std::cout, stop);
    } else {
      throw UsageError("unknown topic verb '" + verb + "'; valid: list, echo, hz, pub");
    }
    return stop.ending() == detail::Ending::signalled && stop.requested()
               ? static_cast<ExitCode>(128 + received_signal())
               : ExitCode::ok;
  });
}

}  // namespace canopy::cli
