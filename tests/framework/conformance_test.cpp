// The conformance suite every component type on the build's plugin path passes:
// its defaults are valid (given the files it needs), configure is harmless to repeat, its declarations are
// complete, and it starts, runs and stops promptly in a graph.
#include <gtest/gtest.h>

#include <cstdlib>

#include "canopy/dataset/euroc_writer.hpp"
#include "context_state.hpp"
#include "host.hpp"
#include "plugin_loader.hpp"
#include "test_support.hpp"

namespace canopy::detail {
namespace {

const ComponentRegistry& shipped_components() {
  static const ComponentRegistry registry = [] {
    ComponentRegistry r;
    load_plugins({CANOPY_PLUGIN_DIR}, r);
    return r;
  }();
  return registry;
}

// A configured instance and its Context (the instance dies first).
struct Configured {
  std::unique_ptr<Context> context;
  std::unique_ptr<Component> instance;
  const ContextState& state() const { return state_of(*context); }
};

// A tiny EuRoC recording (a few IMU samples, no frames) for dataset.euroc.
std::string tiny_euroc_recording() {
  static const std::string mav0 = [] {
    dataset::EurocRecording recording;
    recording.camera = {32, 24, 20, 20, 15.5, 11.5, 0.1, Eigen::Isometry3d::Identity()};
    recording.imu = {Eigen::Isometry3d::Identity(), 200, 1.7e-4, 1.9e-5, 2e-3, 3e-3};
    dataset::EurocWriter writer(::testing::TempDir() + "/conformance_euroc", recording);
    for (int k = 0; k < 5; ++k)
      writer.write_imu(k * 5'000'000, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 9.81));
    writer.flush();
    return writer.mav0();
  }();
  return mav0;
}

// Types that cannot run without a file the user brings get one made for the suite:
// depth.onnx a tiny model from tests/depth/make_onnx_model.py (Debian's python3-onnx);
// the recorders a folder to write to; dataset.euroc a tiny recording; sim.forest a rig file.
std::map<std::string, ProvidedParam> required_params(const std::string& type) {
  if (type == "recorder.flight" || type == "recorder.euroc") {
    return {
        {"directory", {YAML::Node(::testing::TempDir() + "/conformance_" + type), {"conformance", 0, 0}}}};
  }
  if (type == "dataset.euroc") return {{"path", {YAML::Node(tiny_euroc_recording()), {"conformance", 0, 0}}}};
  if (type == "sim.forest") return {{"rig", {YAML::Node(CANOPY_SMALL_RIG), {"conformance", 0, 0}}}};
  if (type != "depth.onnx") return {};
  static const std::string model = [] {
    const std::string path = ::testing::TempDir() + "/conformance_stereo.onnx";
    const std::string command =
        "/usr/bin/python3 " CANOPY_SOURCE_DIR "/tests/depth/make_onnx_model.py " + path + " 32 24";
    if (std::system(command.c_str()) != 0) ADD_FAILURE() << "could not make a test model with: " << command;
    return path;
  }();
  const SourceLocation where{"conformance", 0, 0};
  return {{"model_path", {YAML::Node(model), where}},
          {"input.width", {YAML::Node(32), where}},
          {"input.height", {YAML::Node(24), where}}};
}

Configured configure_with_defaults(const RegisteredType& type) {
  Configured c;
  c.context = std::make_unique<Context>(std::make_unique<ContextState>(
      "conformance", type.entry.type_name, required_params(type.entry.type_name), false));
  c.instance = type.entry.create();
  c.instance->configure(*c.context);
  state_of(*c.context).finish_configure({"conformance", 0, 0});
  return c;
}

class Conformance : public ::testing::TestWithParam<std::string> {
 protected:
  const RegisteredType& type() const { return *shipped_components().find(GetParam()); }
};

TEST_P(Conformance, DefaultsAreValidAndDocumented) {
  const auto configured = configure_with_defaults(type());
  const auto* state = &configured.state();
  EXPECT_TRUE(state->diagnostics.ok()) << state->diagnostics.format();
  EXPECT_FALSE(type().entry.description.empty());
  for (const auto& p : state->params) {
    EXPECT_FALSE(p.spec.description.empty()) << "parameter " << p.spec.name << " has no description";
  }
  EXPECT_TRUE(!state->inputs.empty() || !state->outputs.empty()) << "a component without ports";
}

TEST_P(Conformance, ConfigureTwiceDeclaresTheSame) {
  const auto a = configure_with_defaults(type());
  const auto b = configure_with_defaults(type());
  const auto* first = &a.state();
  const auto* second = &b.state();
  ASSERT_EQ(first->params.size(), second->params.size());
  for (std::size_t i = 0; i < first->params.size(); ++i) {
    EXPECT_EQ(first->params[i].spec.name, second->params[i].spec.name);
    EXPECT_EQ(first->params[i].value, second->params[i].value);
  }
  ASSERT_EQ(first->inputs.size(), second->inputs.size());
  ASSERT_EQ(first->outputs.size(), second->outputs.size());
}

// Bound on every port, the component runs for a moment and stops within the timeout.
TEST_P(Conformance, StartsAndStopsPromptly) {
  const auto configured = configure_with_defaults(type());
  const auto* declared = &configured.state();
  GraphSpec graph;
  graph.name = "conformance";
  graph.stop_timeout = std::chrono::milliseconds(500);
  ComponentSpec spec;
  spec.name = "under_test";
  spec.type = GetParam();
  spec.params = required_params(GetParam());
  spec.where = {"conformance", 0, 0};
  for (const auto& in : declared->inputs)
    spec.inputs.push_back({in.port, "/in/" + in.port, {}, {}, spec.where});
  for (const auto& out : declared->outputs)
    spec.outputs.push_back({out.port, "/out/" + out.port, spec.where});
  graph.components.push_back(spec);
  auto built = build_graph(graph, shipped_components());
  StopControl stop;
  const auto summary = run_graph(*built, stop, ExecutionLimits{std::chrono::milliseconds(200)}, false);
  EXPECT_TRUE(summary.stuck.empty());
  EXPECT_EQ(summary.ending, Ending::finished) << summary.reason;
}

INSTANTIATE_TEST_SUITE_P(ShippedComponents, Conformance,
                         ::testing::ValuesIn(shipped_components().type_names()), [](const auto& info) {
                           std::string name = info.param;
                           std::replace(name.begin(), name.end(), '.', '_');
                           return name;
                         });

}  // namespace
}  // namespace canopy::detail
