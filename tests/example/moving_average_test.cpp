#include "canopy/example/moving_average.hpp"

#include <gtest/gtest.h>

namespace canopy::example {
namespace {

// The mean covers what has arrived until the window fills, then the last `window` values.
TEST(MovingAverage, MeanOfLastWindow) {
  MovingAverage filter(3);
  EXPECT_DOUBLE_EQ(filter.add(3), 3.0);
  EXPECT_DOUBLE_EQ(filter.add(6), 4.5);
  EXPECT_DOUBLE_EQ(filter.add(9), 6.0);
  EXPECT_DOUBLE_EQ(filter.add(12), 9.0);
}

TEST(MovingAverage, RejectsEmptyWindow) { EXPECT_THROW(MovingAverage(0), std::invalid_argument); }

}  // namespace
}  // namespace canopy::example
