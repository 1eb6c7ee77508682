#include "canopy/recorder/flight_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace canopy::recorder {

namespace {
double quantile(const std::vector<double>& sorted, double q) {
  const double position = q * static_cast<double>(sorted.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const auto above = std::min(below + 1, sorted.size() - 1);
  return sorted[below] + (position - static_cast<double>(below)) * (sorted[above] - sorted[below]);
}
}  // namespace

Distribution summarise(std::vector<double> values) {
  if (values.empty()) return {};
  std::sort(values.begin(), values.end());
  const double mean = std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
  return {values.back(), mean, quantile(values, 0.25), quantile(values, 0.5), quantile(values, 0.75)};
}

void FlightStatistics::add(double t, const Eigen::Vector3d& position, double speed) {
  if (samples_ > 0) {
    if (!(t > last_t_)) return;
    distance_m_ += (position - last_position_).norm();
  } else {
    first_t_ = t;
  }
  ++samples_;
  last_t_ = t;
  last_position_ = position;
  speeds_.push_back(speed);
}

bool Decimator::keep(long long stamp_ns) {
  if (period_ns_ <= 0) return true;
  const long long window =
      stamp_ns >= 0 ? stamp_ns / period_ns_ : -((-stamp_ns + period_ns_ - 1) / period_ns_);
  if (last_window_ && window <= *last_window_) return false;
  last_window_ = window;
  return true;
}

}  // namespace canopy::recorder
