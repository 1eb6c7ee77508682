#include "graph_builder.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace canopy::detail {
namespace {

using ::testing::ContainsRegex;
using ::testing::HasSubstr;

// A valid graph builds: instances configured, topics created and typed.
TEST(BuildGraph, WiresTopicsByName) {
  test::TempDir dir;
  const auto graph = test::build_test_graph(dir, R"(components:
  src: {type: example.signal, outputs: {out: /raw}}
  avg: {type: example.moving_average, inputs: {in: /raw}, outputs: {out: /smooth}}
)");
  ASSERT_EQ(graph->components.size(), 2u);
  ASSERT_EQ(graph->bus->topics().size(), 2u);
  EXPECT_EQ(graph->bus->topics()[0]->name(), "/raw");
  EXPECT_EQ(graph->bus->topics()[0]->type(), "canopy_msgs/msg/ScalarStamped");
}

TEST(BuildGraph, UnknownTypeListsKnownTypesNearestFirst) {
  test::TempDir dir;
  EXPECT_THAT(
      test::build_errors(dir, "components:\n  src:\n    type: example.signl\n"),
      ContainsRegex("graph.yaml:3:11: error: unknown component type 'example.signl' for instance 'src'\n"
                    "    known types: example.signal, "));
}

TEST(BuildGraph, ParameterErrors) {
  test::TempDir dir;
  const auto errors = test::build_errors(dir, R"(components:
  src:
    type: example.signal
    params:
      rate_hz: fast
      amplitud: 3
      noise_stddev: -1
)");
  EXPECT_THAT(errors, HasSubstr("graph.yaml:5:16: error: parameter 'rate_hz' of instance 'src' (type "
                                "example.signal): expected a number, got 'fast'\n"
                                "    expected double in [0.001, 1e+06]: samples per second"));
  EXPECT_THAT(errors, HasSubstr("graph.yaml:6:17: error: unknown parameter 'amplitud' for instance 'src' "
                                "(type example.signal)\n    valid parameters: amplitude,"));
  EXPECT_THAT(errors, HasSubstr("graph.yaml:7:21: error: parameter 'noise_stddev' of instance 'src' (type "
                                "example.signal) must be >= 0, got -1"));
}

TEST(BuildGraph, UnboundRequiredInput) {
  test::TempDir dir;
  EXPECT_THAT(
      test::build_errors(dir, "components:\n  avg: {type: example.moving_average}\n"),
      HasSubstr(
          "graph.yaml:2:3: error: required input 'in' (canopy_msgs/msg/ScalarStamped) of instance 'avg' "
          "is not bound to a topic"));
}

TEST(BuildGraph, UnknownPortNames) {
  test::TempDir dir;
  const auto errors = test::build_errors(dir, R"(components:
  src: {type: example.signal, outputs: {output: /raw}}
  avg: {type: example.moving_average, inputs: {in: /raw, input2: /x}}
)");
  EXPECT_THAT(errors,
              HasSubstr("graph.yaml:2:41: error: instance 'src' (type example.signal) has no output port "
                        "'output'\n    output ports: out (canopy_msgs/msg/ScalarStamped)"));
  EXPECT_THAT(errors,
              HasSubstr("has no input port 'input2'\n    input ports: in (canopy_msgs/msg/ScalarStamped)"));
}

TEST(BuildGraph, OneTypePerTopic) {
  test::TempDir dir;
  EXPECT_THAT(test::build_errors(dir, R"(components:
  src: {type: example.signal, outputs: {out: /raw}}
  text: {type: test.text_sink, inputs: {in: /raw}}
)"),
              ContainsRegex("graph.yaml:3:41: error: topic /raw is bound to input 'in' of 'text' of type "
                            "std::(__cxx11::)?basic_string.*, but also to output 'out' of 'src' of type "
                            "canopy_msgs/msg/ScalarStamped \\(.*graph.yaml:2:41\\)"));
}

TEST(BuildGraph, ClockOwnerMustDriveTheClock) {
  test::TempDir dir;
  EXPECT_THAT(test::build_errors(dir, R"(clock: sim
executor: lockstep
components:
  avg: {type: example.moving_average, owns_clock: true, inputs: {in: /x}}
)"),
              HasSubstr("graph.yaml:4:3: error: instance 'avg' is marked owns_clock, but type "
                        "example.moving_average cannot drive the clock"));
}

// All errors are reported at once, not one per attempt.
TEST(BuildGraph, CollectsEveryError) {
  test::TempDir dir;
  try {
    test::build_test_graph(dir, R"(components:
  a: {type: nope}
  b: {type: example.signal, params: {bogus: 1}}
  c: {type: example.moving_average}
)");
    FAIL() << "expected a ValidationError";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.diagnostics().errors().size(), 3u) << e.what();
  }
}

}  // namespace
}  // namespace canopy::detail
