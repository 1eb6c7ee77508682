// tools/experiment --cluster: the same small experiment (two seeds of Table I's elastic
// anchoring over a 10 m out-and-back) flown here and as tasks on a Dask distributed
// cluster of two workers on loopback gives a byte-identical table.json
// (tests/tools/experiment_cluster.py starts the cluster and compares).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace canopy {
namespace {

using ::testing::HasSubstr;

constexpr double kTimeout_s = 900;  // about 70 s on an idle 2-core machine

TEST(ExperimentCluster, GivesTheTablesOfALocalRun) {
  if (test::run_program("/usr/bin/python3", {"-c", "import distributed"}, {}).exit_code != 0)
    GTEST_SKIP()
        << "Dask distributed is not installed (Debian: python3-distributed; tools/setup installs it)";
  test::TempDir dir;
  const auto r = test::run_program(CANOPY_SOURCE_DIR "/tests/tools/experiment_cluster.py",
                                   {CANOPY_SOURCE_DIR, dir.path().string()}, {}, kTimeout_s);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("2 runs on 2 workers of tcp://127.0.0.1:"));
  EXPECT_THAT(r.out, HasSubstr("the tables are identical"));
}

}  // namespace
}  // namespace canopy
