// What a flight did, from the ground-truth track: distance, duration and the speed
// distribution (quantiles by linear interpolation between order statistics).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace canopy::recorder {

// Maximum, mean and quartiles of a set of values (speeds [m/s], planning times [ms]).
struct Distribution {
  double max = 0, mean = 0, q25 = 0, q50 = 0, q75 = 0;
};
// All zero for no values.
Distribution summarise(std::vector<double> values);

class FlightStatistics {
 public:
  // Samples in time order; a sample not after the previous one is ignored.
  void add(double t, const Eigen::Vector3d& position, double speed);
  double distance_m() const { return distance_m_; }
  double duration_s() const { return samples_ ? last_t_ - first_t_ : 0.0; }
  std::size_t samples() const { return samples_; }
  Distribution speeds() const { return summarise(speeds_); }

 private:
  std::size_t samples_ = 0;
  double first_t_ = 0, last_t_ = 0, distance_m_ = 0;
  Eigen::Vector3d last_position_ = Eigen::Vector3d::Zero();
  std::vector<double> speeds_;
};

// Keeps the first sample of every `period_s` window of time (all when 0): streams
// sampled at the same stamps keep the same stamps.
class Decimator {
 public:
  explicit Decimator(double period_s) : period_ns_(static_cast<long long>(period_s * 1e9)) {}
  bool keep(long long stamp_ns);

 private:
  long long period_ns_;
  std::optional<long long> last_window_;
};

}  // namespace canopy::recorder
