// Mean of the last `window` values (fewer until the window has filled).
#pragma once

#include <cstddef>
#include <deque>

namespace canopy::example {

class MovingAverage {
 public:
  explicit MovingAverage(std::size_t window);  // window >= 1
  double add(double value);                    // returns the current mean

 private:
  std::size_t window_;
  std::deque<double> values_;
  double sum_ = 0.0;
};

}  // namespace canopy::example
