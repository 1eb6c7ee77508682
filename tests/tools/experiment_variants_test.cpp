// tools/experiment's variants of the launch graphs (canopy_tools.experiment.variant):
// each is a graph that `canopy check` accepts and that runs the stages it swapped in.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace canopy {
namespace {

using ::testing::HasSubstr;

// The variant of launch/<graph>.yaml that variant(**keywords) writes into dir; its path.
std::string write_variant(const test::TempDir& dir, const std::string& graph, const std::string& keywords) {
  const auto r = test::run_program("/usr/bin/python3",
                                   {"-c", "import sys; sys.path.insert(0, '" CANOPY_SOURCE_DIR
                                          "/tools'); from canopy_tools import experiment; "
                                          "print(experiment.variant('" +
                                              dir.path().string() + "', '" + graph + "', " + keywords + "))"},
                                   {});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.out.substr(0, r.out.find('\n'));
}

struct Variant {
  std::string name, graph, keywords;
  std::vector<std::string> expected;  // in `canopy graph`'s output: "\\nTYPE\"" for an instance's type
};

void PrintTo(const Variant& v, std::ostream* os) { *os << v.graph << " with " << v.keywords; }

std::string type(const std::string& name) { return "\\n" + name + "\""; }

class ExperimentVariant : public ::testing::TestWithParam<Variant> {};

TEST_P(ExperimentVariant, ChecksAndRunsTheSwappedStages) {
  test::TempDir dir;
  const std::string path = write_variant(dir, GetParam().graph, GetParam().keywords);
  const auto check = test::run_canopy({"check", path});
  EXPECT_EQ(check.exit_code, 0) << test::read_file(path) << check.err;
  const auto graph = test::run_canopy({"graph", path});
  for (const std::string& expected : GetParam().expected) EXPECT_THAT(graph.out, HasSubstr(expected));
}

INSTANTIATE_TEST_SUITE_P(TablesOneToThree, ExperimentVariant,
                         ::testing::Values(Variant{"AnchorNoneTruthDepth",
                                                   "forest_out_and_back",
                                                   "anchor='anchor.none', truth_depth=True",
                                                   {type("anchor.none"), type("depth.truth")}},
                                           Variant{"AnchorRigidSgbm",
                                                   "forest_out_and_back",
                                                   "anchor='anchor.rigid'",
                                                   {type("anchor.rigid"), type("depth.sgbm")}},
                                           Variant{"GroundTruthMapping",
                                                   "forest_lawnmower",
                                                   "estimator='estimator.truth', truth_depth=True",
                                                   {type("estimator.truth"), type("depth.truth")}},
                                           Variant{"DriftMapping",  // the default mission flies on SLAM
                                                   "forest_mission",
                                                   "estimator='estimator.drift'",
                                                   {type("estimator.drift"), type("depth.sgbm")}},
                                           Variant{"SlamAnchoring",
                                                   "forest_out_and_back",
                                                   "anchor='anchor.elastic', estimator='estimator.vislam', "
                                                   "truth_depth=True",
                                                   {type("anchor.elastic"), type("estimator.vislam"),
                                                    "\"sim\" -> \"/imu\""}},
                                           Variant{"VioInTheLoop",
                                                   "forest_lawnmower",
                                                   "estimator='estimator.vislam'",
                                                   {type("estimator.vislam"), "\"sim\" -> \"/imu\""}}),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace canopy
