#include "canopy/recorder/reference_sampler.hpp"

#include <algorithm>

namespace canopy::recorder {

std::optional<PoseSample> sample_reference(const std::vector<PoseSample>& states, double t) {
  if (states.empty()) return std::nullopt;
  const auto after = std::upper_bound(states.begin(), states.end(), t,
                                      [](double time, const PoseSample& s) { return time < s.t; });
  PoseSample out;
  if (after == states.begin()) {
    out = states.front();
  } else if (after == states.end()) {
    out = states.back();
  } else {
    const PoseSample& a = *(after - 1);
    const PoseSample& b = *after;
    const double u = (t - a.t) / (b.t - a.t);
    out.position = a.position + u * (b.position - a.position);
    out.orientation = a.orientation.slerp(u, b.orientation);
  }
  out.t = t;
  return out;
}

}  // namespace canopy::recorder
