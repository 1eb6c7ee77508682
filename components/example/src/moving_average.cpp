#include "canopy/example/moving_average.hpp"

#include <stdexcept>

namespace canopy::example {

MovingAverage::MovingAverage(std::size_t window) : window_(window) {
  if (window == 0) throw std::invalid_argument("MovingAverage window must be >= 1");
}

double MovingAverage::add(double value) {
  values_.push_back(value);
  sum_ += value;
  if (values_.size() > window_) {
    sum_ -= values_.front();
    values_.pop_front();
  }
  return sum_ / static_cast<double>(values_.size());
}

}  // namespace canopy::example
