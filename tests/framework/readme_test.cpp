// The README's component example is this repository's tests/components/
// readme_example_component.cpp, verbatim, and it works as the README says.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace canopy {
namespace {

TEST(Readme, ComponentExampleIsTheCompiledFile) {
  const auto readme = test::read_file(std::string(CANOPY_SOURCE_DIR) + "/README.md");
  const auto example =
      test::read_file(std::string(CANOPY_SOURCE_DIR) + "/tests/components/readme_example_component.cpp");
  EXPECT_NE(readme.find(example), std::string::npos)
      << "README.md must contain readme_example_component.cpp verbatim";
}

// The guide's family declaration is the example family's, as it builds.
TEST(Readme, FamilyTemplateIsTheExampleFamilysCMake) {
  const auto readme = test::read_file(std::string(CANOPY_SOURCE_DIR) + "/README.md");
  const auto cmake = test::read_file(std::string(CANOPY_SOURCE_DIR) + "/components/example/CMakeLists.txt");
  const auto begin = cmake.find("canopy_add_component_family(example");
  ASSERT_NE(begin, std::string::npos);
  const std::string call = cmake.substr(begin, cmake.find(")\n", begin) + 2 - begin);
  EXPECT_NE(readme.find("```cmake\n" + call + "```"), std::string::npos)
      << "README.md must show components/example/CMakeLists.txt's call verbatim:\n"
      << call;
}

TEST(Readme, ExampleComponentRuns) {
  test::TempDir dir;
  const auto graph = dir.write("scale.yaml", R"(clock: sim
executor: lockstep
realtime_factor: 0
components:
  src: {type: example.signal, owns_clock: true, params: {rate_hz: 4, offset: 1.5, amplitude: 0, duration_s: 1}, outputs: {out: /raw}}
  scale: {type: example.scale, params: {gain: 3}, inputs: {in: /raw}, outputs: {out: /scaled}}
  rec: {type: example.recorder, inputs: {in: /scaled}}
)");
  const auto r = test::run_canopy({"run", graph, "--plugin-path", CANOPY_README_PLUGIN_DIR});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "stamp_ns,value\n0,4.5\n250000000,4.5\n500000000,4.5\n750000000,4.5\n");
}

}  // namespace
}  // namespace canopy
