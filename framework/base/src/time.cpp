#include "canopy/time.hpp"

#include <cinttypes>
#include <cstdio>
#include <cstdlib>

namespace canopy {

std::string to_string(Time t) {
  const std::int64_t magnitude = t.ns < 0 ? -t.ns : t.ns;
  char text[40];
  std::snprintf(text, sizeof text, "%s%" PRId64 ".%09" PRId64 "s", t.ns < 0 ? "-" : "",
                magnitude / 1'000'000'000, magnitude % 1'000'000'000);
  return text;
}

}  // namespace canopy
