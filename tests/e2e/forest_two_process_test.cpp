// launch/forest_two_process.yaml as a user launches it: the simulator and the autonomy
// stack in two processes over DDS on localhost, on the wall clock. It needs its CPU: ctest
// runs it alone (RUN_SERIAL), since a realtime stack starved by parallel tests drops
// odometry for seconds and crashes for reasons that are not the stack's.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "test_support.hpp"

namespace canopy {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr double kFlightTimeout_s = 600;

TEST(ForestTwoProcess, FliesOverDdsInRealTime) {
  test::TempDir dir;
  const fs::path out = dir.path() / "run";
  std::vector<std::string> args = {"launch", CANOPY_SOURCE_DIR "/launch/forest_two_process.yaml",
                                   "--set",  "recorder.directory=" + out.string(),
                                   "--set",  "sim.export_dir=" + out.string(),
                                   "--set",  "submapper.export_mesh=''"};
  // One goal straight ahead: on the wall clock a loaded machine drops frames, and a goal
  // behind the vehicle (as in the lawnmower's turns) can then take longer than CI allows.
  for (const char* set : {"mission.length_m=12", "mission.width_m=0"}) {
    args.push_back("--set");
    args.push_back(set);
  }
  const auto r = test::run_canopy(args, -1, kFlightTimeout_s);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("started process 'sim'"));
  EXPECT_THAT(r.err, HasSubstr("started process 'autonomy'"));
  EXPECT_THAT(r.err, HasSubstr("mission completed: 1 of 1 goals reached"));
  const std::string flight = test::read_file((out / "flight.json").string());
  EXPECT_THAT(flight, HasSubstr("\"collisions\":0,"));
  EXPECT_GT(std::count(std::istreambuf_iterator<char>(std::ifstream(out / "truth.tum").rdbuf()), {}, '\n'),
            100);
  EXPECT_THAT(flight, HasSubstr("\"distance_m\":1"));  // 10–20 m flown
}

}  // namespace
}  // namespace canopy
