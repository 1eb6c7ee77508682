#include "canopy/mpc/reference_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace canopy::mpc {

ReferenceTrajectory::ReferenceTrajectory(std::int64_t start_ns, std::vector<TrajectorySample> samples)
    : start_ns_(start_ns), samples_(std::move(samples)) {
  for (std::size_t i = 1; i < samples_.size(); ++i) {
    if (!(samples_[i].t > samples_[i - 1].t)) {
      throw std::invalid_argument("ReferenceTrajectory: sample times must increase (sample " +
                                  std::to_string(i) + ")");
    }
  }
}

ReferenceTrajectory ReferenceTrajectory::hold(const ReferencePoint& point) {
  ReferencePoint rest = point;
  rest.velocity.setZero();
  rest.acceleration.setZero();
  return ReferenceTrajectory(0, {TrajectorySample{0.0, rest}});
}

ReferencePoint ReferenceTrajectory::at(std::int64_t time_ns) const {
  if (samples_.empty()) throw std::logic_error("ReferenceTrajectory::at on an empty trajectory");
  const double t = static_cast<double>(time_ns - start_ns_) * 1e-9;
  if (t <= samples_.front().t) return samples_.front().point;
  if (t >= samples_.back().t) {
    ReferencePoint end = samples_.back().point;  // the trajectory is over: hover at its end
    end.velocity.setZero();
    end.acceleration.setZero();
    return end;
  }
  const auto next = std::upper_bound(samples_.begin(), samples_.end(), t,
                                     [](double value, const TrajectorySample& s) { return value < s.t; });
  const auto& b = *next;
  const auto& a = *(next - 1);
  const double w = (t - a.t) / (b.t - a.t);
  ReferencePoint p;
  p.position = (1 - w) * a.point.position + w * b.point.position;
  p.velocity = (1 - w) * a.point.velocity + w * b.point.velocity;
  p.acceleration = (1 - w) * a.point.acceleration + w * b.point.acceleration;
  const double dyaw = std::remainder(b.point.yaw - a.point.yaw, 2 * M_PI);
  p.yaw = a.point.yaw + w * dyaw;
  return p;
}

std::vector<ReferencePoint> ReferenceTrajectory::window(std::int64_t time_ns, int horizon,
                                                        double step_s) const {
  std::vector<ReferencePoint> points;
  points.reserve(static_cast<std::size_t>(horizon) + 1);
  for (int k = 0; k <= horizon; ++k)
    points.push_back(at(time_ns + static_cast<std::int64_t>(k * step_s * 1e9)));
  return points;
}

}  // namespace canopy::mpc
