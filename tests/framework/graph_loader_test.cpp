#include "graph_spec.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace canopy::detail {
namespace {

using ::testing::ContainsRegex;
using ::testing::HasSubstr;

// The text of the ValidationError that loading `yaml` throws ("" if none).
std::string load_errors(const test::TempDir& dir, const std::string& yaml, LoadOptions options = {}) {
  const std::string path = dir.write("graph.yaml", yaml);
  try {
    load_graph(path, options);
  } catch (const ValidationError& e) {
    return e.what();
  }
  return "";
}

// A complete graph: settings, params from a file, inline and --set (in that order of precedence).
TEST(LoadGraph, ReadsSettingsComponentsAndParamPrecedence) {
  test::TempDir dir;
  dir.write("configs/source.yaml", "rate_hz: 10\nseed: 1\ncamera:\n  fx: 380\n");
  const std::string path = dir.write("launch/g.yaml", R"(graph: demo
clock: sim
executor: lockstep
realtime_factor: 0
on_error: restart
components:
  src:
    type: example.signal
    owns_clock: true
    params_file: source.yaml
    params: {seed: 2}
    outputs: {out: /raw}
  avg:
    type: example.moving_average
    inputs:
      in: {topic: /raw, queue_depth: 3, policy: block}
)");
  LoadOptions options;
  options.overrides.push_back(*parse_param_override("src.seed=3", nullptr));
  const GraphSpec g = load_graph(path, options);
  EXPECT_EQ(g.name, "demo");
  EXPECT_EQ(g.clock, ClockKind::sim);
  EXPECT_EQ(g.executor, ExecutorKind::lockstep);
  EXPECT_EQ(g.on_error, ErrorPolicy::restart);
  EXPECT_EQ(g.realtime_factor, 0.0);
  ASSERT_EQ(g.components.size(), 2u);
  const auto& src = g.components[0];
  EXPECT_TRUE(src.owns_clock);
  EXPECT_EQ(src.params.at("rate_hz").value.Scalar(), "10");
  EXPECT_EQ(src.params.at("camera.fx").value.Scalar(), "380");  // nested maps are dotted names
  EXPECT_EQ(src.params.at("seed").value.Scalar(), "3");
  EXPECT_EQ(src.params.at("seed").where.file, "--set src.seed=3");
  EXPECT_THAT(src.params.at("rate_hz").where.str(), HasSubstr("configs/source.yaml:1:10"));
  ASSERT_EQ(g.components[1].inputs.size(), 1u);
  EXPECT_EQ(g.components[1].inputs[0].queue_depth, 3u);
  EXPECT_EQ(g.components[1].inputs[0].policy, QueuePolicy::block);
}

TEST(LoadGraph, YamlSyntaxErrorHasLine) {
  test::TempDir dir;
  EXPECT_THAT(load_errors(dir, "components:\n  a: {type: x\n  b: 1\n"),
              ContainsRegex("graph.yaml:[0-9]+:[0-9]+: error: YAML syntax error"));
}

TEST(LoadGraph, UnknownKeysSuggestTheNearest) {
  test::TempDir dir;
  const auto errors = load_errors(dir, "clok: sim\ncomponents:\n  a:\n    type: x\n    parms: {}\n");
  EXPECT_THAT(errors, ContainsRegex("graph.yaml:1:1: error: unknown key 'clok'\n    valid keys: clock,"));
  EXPECT_THAT(
      errors,
      ContainsRegex("graph.yaml:5:5: error: unknown key 'parms' in instance 'a'\n    valid keys: params,"));
}

TEST(LoadGraph, BadSettingValues) {
  test::TempDir dir;
  const auto errors =
      load_errors(dir, "clock: simm\non_error: explode\nrealtime_factor: -1\ncomponents: {}\n");
  EXPECT_THAT(errors, HasSubstr("graph.yaml:1:8: error: 'clock' must be one of: system, sim, got 'simm'"));
  EXPECT_THAT(errors, HasSubstr("graph.yaml:2:11: error: 'on_error' must be one of: stop, restart, ignore"));
  EXPECT_THAT(errors, HasSubstr("graph.yaml:3:18: error: 'realtime_factor' must be >= 0, got -1"));
}

TEST(LoadGraph, DuplicateInstanceInOneFile) {
  test::TempDir dir;
  EXPECT_THAT(
      load_errors(dir, "components:\n  a: {type: x}\n  a: {type: y}\n"),
      ContainsRegex("graph.yaml:3:3: error: duplicate instance 'a'\n    first defined at .*graph.yaml:2:3"));
}

TEST(LoadGraph, DuplicateInstanceAcrossIncludes) {
  test::TempDir dir;
  dir.write("part.yaml", "components:\n  a: {type: x}\n");
  EXPECT_THAT(
      load_errors(dir, "include: part.yaml\ncomponents:\n  a: {type: y}\n"),
      ContainsRegex("graph.yaml:3:3: error: duplicate instance 'a'\n    first defined at .*part.yaml:2:3"));
}

TEST(LoadGraph, IncludesMergeComponentsButNotSettings) {
  test::TempDir dir;
  dir.write("part.yaml", "components:\n  b: {type: y}\n");
  dir.write("settings.yaml", "clock: sim\n");
  const std::string path = dir.write("ok.yaml", "include: [part.yaml]\ncomponents:\n  a: {type: x}\n");
  EXPECT_EQ(load_graph(path).components.size(), 2u);
  EXPECT_THAT(
      load_errors(dir, "include: settings.yaml\n"),
      HasSubstr("settings.yaml:1:1: error: 'clock' is a graph setting, not allowed in an included file"));
}

TEST(LoadGraph, IncludeExceptLeavesOutNamedInstancesForTheIncluderToDefine) {
  test::TempDir dir;
  dir.write("part.yaml", "components:\n  a: {type: x}\n  b: {type: y}\n");
  const std::string path =
      dir.write("ok.yaml", "include: [{file: part.yaml, except: [a]}]\ncomponents:\n  a: {type: z}\n");
  const auto graph = load_graph(path);
  ASSERT_EQ(graph.components.size(), 2u);
  EXPECT_EQ(graph.components[0].name, "b");
  EXPECT_EQ(graph.components[1].type, "z");
  EXPECT_THAT(
      load_errors(dir, "include: [{file: part.yaml, except: [c]}]\n"),
      HasSubstr("graph.yaml:1:38: error: except: part.yaml has no instance 'c'\n    its instances: "));
  EXPECT_THAT(load_errors(dir, "include: [{except: [a]}]\n"), HasSubstr("error: include without 'file'"));
  EXPECT_THAT(load_errors(dir, "include: [{file: part.yaml, only: [a]}]\n"),
              HasSubstr("error: unknown or malformed include key 'only'"));
}

// A variant of a whole graph: its settings (overridable), includes and components, less
// the instances the variant defines its own way.
TEST(LoadGraph, ExtendsAWholeGraphAndChangesWhatItNames) {
  test::TempDir dir;
  dir.write("part.yaml", "components:\n  b: {type: y}\n");
  dir.write(
      "base.yaml",
      "graph: base\nclock: system\nstop_timeout_s: 2\ninclude: part.yaml\ncomponents:\n  a: {type: x}\n");
  const auto graph = load_graph(
      dir.write("variant.yaml",
                "stop_timeout_s: 5\ncomponents:\n  b: {type: z}\nextends: {file: base.yaml, except: [b]}\n"));
  EXPECT_EQ(graph.name, "base");
  EXPECT_EQ(graph.stop_timeout, std::chrono::seconds(5));
  ASSERT_EQ(graph.components.size(), 2u);
  EXPECT_EQ(graph.components[0].name, "a");
  EXPECT_EQ(graph.components[1].type, "z");
  EXPECT_EQ(load_graph(dir.write("plain.yaml", "extends: base.yaml\n")).components.size(), 2u);
  EXPECT_THAT(
      load_errors(dir, "extends: base.yaml\ncomponents:\n  a: {type: w}\n"),
      ContainsRegex("graph.yaml:3:3: error: duplicate instance 'a'\n    first defined at .*base.yaml:6:3"));
  EXPECT_THAT(load_errors(dir, "extends: {file: base.yaml, except: [c]}\n"),
              HasSubstr("error: except: base.yaml has no instance 'c'"));
  EXPECT_THAT(load_errors(dir, "extends: {file: base.yaml, only: [a]}\n"),
              HasSubstr("error: unknown or malformed extends key 'only'"));
  EXPECT_THAT(load_errors(dir, "extends: [base.yaml]\n"), HasSubstr("error: 'extends' must be a graph file"));
  dir.write("part2.yaml", "extends: base.yaml\n");
  EXPECT_THAT(
      load_errors(dir, "include: part2.yaml\n"),
      HasSubstr("part2.yaml:1:1: error: 'extends' is a graph setting, not allowed in an included file"));
  dir.write("loop.yaml", "extends: graph.yaml\n");
  EXPECT_THAT(load_errors(dir, "extends: loop.yaml\n"), HasSubstr("error: include cycle"));
}

TEST(LoadGraph, MissingIncludeAndParamsFile) {
  test::TempDir dir;
  const auto errors =
      load_errors(dir, "include: nope.yaml\ncomponents:\n  a:\n    type: x\n    params_file: missing.yaml\n");
  EXPECT_THAT(errors, ContainsRegex("graph.yaml:1:10: error: file not found: .*nope.yaml"));
  EXPECT_THAT(errors,
              ContainsRegex("graph.yaml:5:18: error: params file not found: missing.yaml\n    searched: "));
}

TEST(LoadGraph, IncludeCycle) {
  test::TempDir dir;
  dir.write("b.yaml", "include: graph.yaml\n");
  EXPECT_THAT(load_errors(dir, "include: b.yaml\n"), HasSubstr("error: include cycle"));
}

TEST(LoadGraph, InstanceAndTopicNames) {
  test::TempDir dir;
  const auto errors = load_errors(
      dir, "components:\n  9bad: {type: x}\n  a:\n    type: x\n    outputs: {out: no_slash}\n  b: {}\n");
  EXPECT_THAT(errors, HasSubstr("graph.yaml:2:3: error: invalid instance name '9bad'"));
  EXPECT_THAT(errors, HasSubstr("graph.yaml:5:20: error: invalid topic name 'no_slash'"));
  EXPECT_THAT(errors, HasSubstr("graph.yaml:6:3: error: instance 'b' has no 'type'"));
}

TEST(LoadGraph, ClockRules) {
  test::TempDir dir;
  const auto two = load_errors(dir,
                               "clock: sim\nexecutor: lockstep\ncomponents:\n"
                               "  a: {type: x, owns_clock: true}\n  b: {type: x, owns_clock: true}\n");
  EXPECT_THAT(two, HasSubstr("graph.yaml:5:3: error: two clock owners: 'a'"));
  EXPECT_THAT(load_errors(dir, "clock: sim\ncomponents:\n  a: {type: x}\n"),
              HasSubstr("graph.yaml:1:8: error: clock: sim needs a component with owns_clock: true"));
  EXPECT_THAT(load_errors(dir, "executor: lockstep\ncomponents: {}\n"),
              HasSubstr("graph.yaml:1:11: error: executor: lockstep needs clock: sim"));
  EXPECT_THAT(load_errors(dir, "components:\n  a: {type: x, owns_clock: true}\n"),
              HasSubstr("has owns_clock: true but the graph uses clock: system"));
}

TEST(LoadGraph, OverridesNameExistingInstances) {
  test::TempDir dir;
  LoadOptions options;
  options.overrides.push_back(*parse_param_override("sourse.rate=3", nullptr));
  EXPECT_THAT(load_errors(dir, "components:\n  source: {type: x}\n", options),
              HasSubstr("--set sourse.rate=3: error: no instance 'sourse' in graph"));
  std::string why;
  EXPECT_FALSE(parse_param_override("noequals", &why));
  EXPECT_THAT(why, HasSubstr("expected --set INSTANCE.PARAM=VALUE"));
}

TEST(LoadGraph, MissingFile) { EXPECT_THROW(load_graph("/nonexistent/graph.yaml"), ValidationError); }

}  // namespace
}  // namespace canopy::detail
