#include "canopy/example/sample_csv.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

namespace canopy::example {
namespace {

// Values are written with enough digits to read back the same double.
TEST(SampleCsv, RoundTripPrecision) {
  const double value = 0.1 + 0.2;
  const std::string line = to_csv_line(Sample{-5, value});
  EXPECT_EQ(line, "-5,0.30000000000000004\n");
  EXPECT_EQ(std::strtod(line.c_str() + 3, nullptr), value);
}

}  // namespace
}  // namespace canopy::example
