// tools/experiment density (canopy_tools.experiment.density): one run of the default
// mission per density and seed, with the density set on the simulator's forest, and a
// table that reports every run (a failed one with its folder) and each density's totals.
// The flights are replaced by metrics in the shape canopy_tools.fly writes them, so the
// table logic runs in a second.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace canopy {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// Runs `body` in Python with canopy_tools.experiment imported as `experiment` and its
// run_experiment replaced: every run gets the metrics `metrics(run)` returns (trees700-seed2
// collides), except trees467-seed2, which leaves none; `flown` lists the runs.
test::ProcessResult run_with_fake_flights(const std::string& body) {
  const std::string script =
      "import sys\n"
      "sys.path.insert(0, '" CANOPY_SOURCE_DIR
      "/tools')\n"
      "from canopy_tools import experiment\n"
      "def metrics(run):\n"
      "    collided = run.name == 'trees700-seed2'\n"
      "    return {'mission': {'completed': not collided, 'goals_reached': 5 if collided else 7, "
      "'goals_total': 7,\n"
      "                        'collisions': 1 if collided else 0, 'ended': 'collision' if collided else "
      "'done'},\n"
      "            'speed': {'mean': 1.5, 'max': 3.0}, 'distance_m': 150.0, 'duration_sim_s': 100.0,\n"
      "            'ate': {'rmse_m': 0.2}, 'loops': {'closed': 3, 'false': 0}}\n"
      "flown = []\n"
      "def fake(runs, args, out):\n"
      "    flown.extend(runs)\n"
      "    return [(run, None if run.name == 'trees467-seed2' else metrics(run)) for run in runs]\n"
      "experiment.run_experiment = fake\n" +
      body;
  return test::run_program("/usr/bin/python3", {"-c", script}, {});
}

TEST(DensityExperiment, FliesTheDefaultMissionAtEveryDensityAndSeed) {
  test::TempDir dir;
  const auto r = run_with_fake_flights(
      "experiment.main(['density', '--densities', '467,700', '--seeds', '2', '--out', '" +
      dir.path().string() +
      "'])\n"
      "for run in flown: print('RUN', run.name, run.graph, run.seed, ' '.join(run.sets))\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("RUN trees467-seed1 forest_mission 1 sim.forest.trees_per_hectare=467"));
  EXPECT_THAT(r.out, HasSubstr("RUN trees700-seed2 forest_mission 2 sim.forest.trees_per_hectare=700"));
  EXPECT_THAT(r.out, Not(HasSubstr("trees378")));  // only the densities asked for
  const std::string table = test::read_file(dir.path() / "table.md");
  EXPECT_THAT(table, HasSubstr("| 700 | 2 | no: collision | 5 / 7 | 1 |"));
  EXPECT_THAT(table, HasSubstr("| 467 | 2 | run failed (see trees467-seed2/fly.log) |"));
  EXPECT_THAT(table, HasSubstr("| **467: all seeds** | 1 of 2 evaluated | 1 | 7 / 7 | 0 |"));
  EXPECT_THAT(table, HasSubstr("| **700: all seeds** | 2 of 2 evaluated | 1 | 12 / 14 | 1 |"));
}

TEST(DensityExperiment, ADensityThatIsNoNumberIsRefusedWithTheOption) {
  const auto r = run_with_fake_flights("experiment.main(['density', '--densities', '467,many'])\n");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--densities"));
  EXPECT_THAT(r.err, HasSubstr("many"));
}

}  // namespace
}  // namespace canopy
