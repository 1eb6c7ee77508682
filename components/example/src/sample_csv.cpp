#include "canopy/example/sample_csv.hpp"

#include <cinttypes>
#include <cstdio>

namespace canopy::example {

std::string to_csv_line(const Sample& sample) {
  char line[64];
  std::snprintf(line, sizeof line, "%" PRId64 ",%.17g\n", sample.stamp_ns, sample.value);
  return line;
}

}  // namespace canopy::example
