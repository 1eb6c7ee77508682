// What a component declared through its Context, and the hooks through which a
// running Context reaches its executor. Owned by the Context, read by the graph
// builder (validation, wiring) and by the component's runtime (dispatch).
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "canopy/context.hpp"
#include "diagnostics.hpp"

namespace canopy::detail {

class Topic;

// A value the graph (or --set) gives a parameter, with where it was written.
struct ProvidedParam {
  YAML::Node value;
  SourceLocation where;
};

struct ParamRecord {
  ParamSpec spec;
  ParamValue value;
  bool from_graph = false;
};

struct InputDeclaration {
  std::string port;
  std::string type;
  SubscribeOptions options;
  ErasedCallback callback;
  ErasedStamp stamp;
};

class ContextState;

// An output port as the framework sees it: bound to one topic, or to none.
class BoundOutputPort : public OutputPort {
 public:
  BoundOutputPort(ContextState* owner, std::string port) : owner_(owner), port_(std::move(port)) {}
  void publish(std::shared_ptr<const void> message) override;
  bool bound() const override { return topic_ != nullptr; }
  bool has_subscribers() const override;
  void bind(Topic* topic) { topic_ = topic; }
  const std::string& port() const { return port_; }

 private:
  ContextState* owner_;
  std::string port_;
  Topic* topic_ = nullptr;
};

struct OutputDeclaration {
  std::string port;
  std::string type;
  std::string description;
  std::unique_ptr<BoundOutputPort> binding;
};

struct TimerDeclaration {
  std::string name;
  Duration period;
  std::function<void()> callback;
};

// The executor's side of a running Context. Absent while only describing or checking.
class ContextServices {
 public:
  virtual ~ContextServices() = default;
  virtual Time now() const = 0;
  virtual void submit_job(std::string name, ErasedJob job) = 0;
  virtual void request_stop(std::string reason, bool failed) = 0;
  virtual void record_stage_time(const std::string& stage, double seconds) = 0;
};

class ContextState : public LogSink {
 public:
  ContextState(std::string instance, std::string type, std::map<std::string, ProvidedParam> provided,
               bool owns_clock);

  // Called once configure returned: reports provided parameters nobody declared.
  void finish_configure(const SourceLocation& component_location);
  void require_configuring(std::string_view what) const;
  void require_running(std::string_view what) const;

  void write(LogLevel level, std::string_view line) const override;

  const std::string instance;
  const std::string type;
  const std::map<std::string, ProvidedParam> provided;
  const bool owns_clock;

  bool configuring = true;
  std::vector<ParamRecord> params;
  std::vector<InputDeclaration> inputs;
  std::vector<OutputDeclaration> outputs;
  std::vector<TimerDeclaration> timers;
  std::function<Time(Time)> clock_step;
  std::map<std::string, std::string, std::less<>>
      bound_inputs;  // port → topic, filled when the graph is wired
  Diagnostics diagnostics;
  ContextServices* services = nullptr;
  Logger logger{this};
};

}  // namespace canopy::detail
