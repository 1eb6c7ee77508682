// The topic type name of canopy::example::Sample.
#pragma once

#include "canopy/example/sample.hpp"
#include "canopy/message.hpp"

template <>
struct canopy::MessageTraits<canopy::example::Sample> {
  static std::string name() { return "canopy_example/Sample"; }
};
