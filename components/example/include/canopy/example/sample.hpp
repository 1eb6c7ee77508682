// A timestamped scalar: the message of the example components.
#pragma once

#include <cstdint>

namespace canopy::example {

struct Sample {
  std::int64_t stamp_ns = 0;  // time of the value, on the graph clock
  double value = 0.0;
};

}  // namespace canopy::example
