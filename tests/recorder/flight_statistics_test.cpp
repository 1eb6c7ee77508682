#include "canopy/recorder/flight_statistics.hpp"

#include <gtest/gtest.h>

namespace canopy::recorder {
namespace {

TEST(Summarise, QuantilesInterpolateOrderStatistics) {
  const Distribution s = summarise({4, 1, 3, 2, 5});
  EXPECT_DOUBLE_EQ(s.max, 5);
  EXPECT_DOUBLE_EQ(s.mean, 3);
  EXPECT_DOUBLE_EQ(s.q25, 2);
  EXPECT_DOUBLE_EQ(s.q50, 3);
  EXPECT_DOUBLE_EQ(s.q75, 4);
  EXPECT_DOUBLE_EQ(summarise({1, 2}).q25, 1.25);
  EXPECT_DOUBLE_EQ(summarise({}).max, 0);
}

TEST(FlightStatistics, DistanceDurationAndSpeedsOfATrack) {
  FlightStatistics f;
  f.add(10.0, {0, 0, 1}, 0.0);
  f.add(11.0, {3, 4, 1}, 5.0);
  f.add(11.0, {9, 9, 9}, 99.0);  // not after the previous sample: ignored
  f.add(12.0, {3, 4, 2}, 1.0);
  EXPECT_DOUBLE_EQ(f.distance_m(), 6.0);
  EXPECT_DOUBLE_EQ(f.duration_s(), 2.0);
  EXPECT_EQ(f.samples(), 3u);
  EXPECT_DOUBLE_EQ(f.speeds().max, 5.0);
  EXPECT_DOUBLE_EQ(FlightStatistics().duration_s(), 0.0);
}

TEST(Decimator, KeepsTheFirstSampleOfEachWindow) {
  Decimator d(0.02);
  std::vector<long long> kept;
  for (long long t = 0; t <= 100'000'000; t += 5'000'000)  // 5 ms steps over 0.1 s
    if (d.keep(t)) kept.push_back(t);
  EXPECT_EQ(kept, (std::vector<long long>{0, 20'000'000, 40'000'000, 60'000'000, 80'000'000, 100'000'000}));
  EXPECT_FALSE(d.keep(50'000'000));  // back in time
  Decimator all(0);
  EXPECT_TRUE(all.keep(1));
  EXPECT_TRUE(all.keep(1));
}

}  // namespace
}  // namespace canopy::recorder
