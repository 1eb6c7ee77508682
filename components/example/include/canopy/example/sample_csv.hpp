// Samples as CSV lines "stamp_ns,value", with the value in round-trip precision
// (%.17g), so equal runs give byte-identical files.
#pragma once

#include <string>

#include "canopy/example/sample.hpp"

namespace canopy::example {

inline constexpr const char* kSampleCsvHeader = "stamp_ns,value\n";
std::string to_csv_line(const Sample& sample);

}  // namespace canopy::example
