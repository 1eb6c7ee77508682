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
                                   "--set",  "submapper.export_mesh=''",
                                   "--set",  "sim.rig=" CANOPY_FOREST_RIG};
  // The 3-goal lawnmower: along a 12 m lane, across to the next, and back along it (the
  // last goal behind the vehicle).
  for (const char* set : {"mission.length_m=12", "mission.width_m=10"}) {
    args.push_back("--set");
    args.push_back(set);
  }
  const auto r = test::run_canopy(args, -1, kFlightTimeout_s);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("started process 'sim'"));
  EXPECT_THAT(r.err, HasSubstr("started process 'autonomy'"));
  EXPECT_THAT(r.err, HasSubstr("mission completed: 3 of 3 goals reached"));
  const std::string flight = test::read_file((out / "flight.json").string());
  EXPECT_THAT(flight, HasSubstr("\"collisions\":0,"));
  EXPECT_GT(std::count(std::istreambuf_iterator<char>(std::ifstream(out / "truth.tum").rdbuf()), {}, '\n'),
            100);
  const auto at = flight.find("\"distance_m\":");
  ASSERT_NE(at, std::string::npos) << flight;
  const double distance_m = std::stod(flight.substr(at + 13));
  EXPECT_GT(distance_m, 30);  // the lanes are 12 + 10 + 12 m
  EXPECT_LT(distance_m, 70);
}

}  // namespace
}  // namespace canopy
