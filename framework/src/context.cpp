#include "canopy/context.hpp"

#include <stdexcept>

#include "context_state.hpp"
#include "log_output.hpp"
#include "topic.hpp"
#include "yaml_values.hpp"

namespace canopy {

namespace detail {

ContextState::ContextState(std::string instance_name, std::string type_name,
                           std::map<std::string, ProvidedParam> provided_params, bool owns)
    : instance(std::move(instance_name)),
      type(std::move(type_name)),
      provided(std::move(provided_params)),
      owns_clock(owns) {}

void ContextState::finish_configure(const SourceLocation& component_location) {
  configuring = false;
  std::vector<std::string> declared;
  for (const auto& p : params) declared.push_back(p.spec.name);
  for (const auto& entry : provided) {
    const std::string& name = entry.first;
    const ProvidedParam& value = entry.second;
    const bool known =
        std::any_of(params.begin(), params.end(), [&](const ParamRecord& p) { return p.spec.name == name; });
    if (!known) {
      diagnostics.error(
          value.where, "unknown parameter '" + name + "' for instance '" + instance + "' (type " + type + ")",
          "valid parameters: " + join_candidates(name, declared));
    }
  }
  if (owns_clock && !clock_step) {
    diagnostics.error(
        component_location,
        "instance '" + instance + "' is marked owns_clock, but type " + type + " cannot drive the clock",
        "mark the component that owns the clock (e.g. the simulator) instead");
  }
}

void ContextState::require_configuring(std::string_view what) const {
  if (!configuring) {
    throw std::logic_error("instance '" + instance + "' (type " + type + "): " + std::string(what) +
                           " is only allowed in configure()");
  }
}

void ContextState::require_running(std::string_view what) const {
  if (services == nullptr) {
    throw std::logic_error("instance '" + instance + "' (type " + type + "): " + std::string(what) +
                           " needs a running graph; call it from start() or a callback");
  }
}

void ContextState::write(LogLevel level, std::string_view line) const {
  write_log_line(level, instance, services != nullptr ? std::optional<Time>(services->now()) : std::nullopt,
                 line);
}

bool BoundOutputPort::has_subscribers() const { return topic_ != nullptr && !topic_->subscribers().empty(); }

void BoundOutputPort::publish(std::shared_ptr<const void> message) {
  owner_->require_running("publishing on port '" + port_ + "'");
  if (topic_ != nullptr) topic_->publish(message, owner_->services->now());
}

}  // namespace detail

Context::Context(std::unique_ptr<detail::ContextState> state) : state_(std::move(state)) {}
Context::~Context() = default;

ParamValue Context::declare_param(ParamSpec spec) {
  auto& s = *state_;
  s.require_configuring("declaring parameter '" + spec.name + "'");
  for (const auto& p : s.params) {
    if (p.spec.name == spec.name) {
      throw std::logic_error("type " + s.type + " declares parameter '" + spec.name + "' twice");
    }
  }
  if (const std::string why = check_bounds(spec.default_value, spec.bounds); !why.empty()) {
    throw std::logic_error("type " + s.type + ": default of parameter '" + spec.name + "' " + why);
  }
  detail::ParamRecord record{std::move(spec), {}, false};
  record.value = record.spec.default_value;
  const ParamSpec& declared = record.spec;
  if (const auto it = s.provided.find(declared.name); it != s.provided.end()) {
    const std::string what =
        "parameter '" + declared.name + "' of instance '" + s.instance + "' (type " + s.type + ")";
    std::string expected = "expected ";
    expected += to_string(declared.type);
    if (!declared.bounds.empty()) expected.append(" ").append(describe(declared.bounds));
    expected.append(": ").append(declared.description);
    std::string why;
    if (auto value = detail::param_value_from_yaml(it->second.value, declared.type, &why)) {
      why = check_bounds(*value, declared.bounds);
      if (why.empty()) {
        record.value = std::move(*value);
        record.from_graph = true;
      } else {
        s.diagnostics.error(it->second.where, what + " " + why, expected);
      }
    } else {
      s.diagnostics.error(it->second.where, what + ": " + why, expected);
    }
  }
  s.params.push_back(std::move(record));
  return s.params.back().value;
}

detail::OutputPort* Context::declare_output(std::string_view port, std::string type,
                                            std::string_view description) {
  auto& s = *state_;
  s.require_configuring("declaring output port '" + std::string(port) + "'");
  for (const auto& o : s.outputs) {
    if (o.port == port) {
      throw std::logic_error("type " + s.type + " declares output port '" + o.port + "' twice");
    }
  }
  s.outputs.push_back({std::string(port), std::move(type), std::string(description),
                       std::make_unique<detail::BoundOutputPort>(&s, std::string(port))});
  return s.outputs.back().binding.get();
}

void Context::declare_input(std::string_view port, std::string type, SubscribeOptions options,
                            detail::ErasedCallback callback, detail::ErasedStamp stamp) {
  auto& s = *state_;
  s.require_configuring("subscribing to input port '" + std::string(port) + "'");
  for (const auto& i : s.inputs) {
    if (i.port == port) {
      throw std::logic_error("type " + s.type + " declares input port '" + i.port + "' twice");
    }
  }
  if (options.queue_depth == 0) {
    throw std::logic_error("type " + s.type + ": input port '" + std::string(port) +
                           "' has queue_depth 0; it must be > 0");
  }
  s.inputs.push_back({std::string(port), std::move(type), std::move(options), std::move(callback), stamp});
}

void Context::timer(std::string_view name, Duration period, std::function<void()> callback) {
  auto& s = *state_;
  s.require_configuring("declaring timer '" + std::string(name) + "'");
  if (period.count() <= 0) {
    throw std::invalid_argument("instance '" + s.instance + "': timer '" + std::string(name) +
                                "' needs a period > 0");
  }
  s.timers.push_back({std::string(name), period, std::move(callback)});
}

detail::ContextState& detail::state_of(Context& context) { return *context.state_; }

bool Context::owns_clock() const { return state_->owns_clock; }

bool Context::input_bound(std::string_view port) const { return state_->bound_inputs.contains(port); }

std::string Context::input_topic(std::string_view port) const {
  const auto it = state_->bound_inputs.find(port);
  return it == state_->bound_inputs.end() ? std::string() : it->second;
}

void Context::drive_clock(std::function<Time(Time)> step) {
  auto& s = *state_;
  s.require_configuring("drive_clock");
  if (!s.owns_clock) {
    throw std::logic_error("instance '" + s.instance + "' (type " + s.type +
                           ") called drive_clock but the graph does not mark it owns_clock: true");
  }
  s.clock_step = std::move(step);
}

StageTimer::StageTimer(Context& context, std::string_view stage)
    : context_(context), stage_(stage), began_(std::chrono::steady_clock::now()) {}

StageTimer::~StageTimer() {
  context_.record_stage_time(
      stage_, std::chrono::duration<double>(std::chrono::steady_clock::now() - began_).count());
}

void Context::record_stage_time(const std::string& stage, double seconds) {
  if (state_->services != nullptr) state_->services->record_stage_time(stage, seconds);
}

Time Context::now() const { return state_->services != nullptr ? state_->services->now() : Time{}; }

const Logger& Context::log() const { return state_->logger; }
const std::string& Context::instance_name() const { return state_->instance; }
const std::string& Context::type_name() const { return state_->type; }

void Context::submit_job(std::string_view name, detail::ErasedJob job) {
  state_->require_running("run_in_background('" + std::string(name) + "')");
  state_->services->submit_job(std::string(name), std::move(job));
}

void Context::request_stop(std::string_view reason, bool failed) {
  state_->require_running("request_stop");
  state_->services->request_stop(state_->instance + ": " + std::string(reason), failed);
}

}  // namespace canopy
