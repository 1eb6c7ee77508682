#include "canopy/estimator/slam/detection_consistency.hpp"

#include <cmath>
#include <stdexcept>

#include "canopy/estimator/vio/so3.hpp"

namespace canopy::estimator::slam {

bool DetectionConsistencyOptions::IsValid(std::string* error) const {
  const auto fail = [error](const char* what, auto value) {
    return invalid(error, "DetectionConsistencyOptions: ", what, ", got ", value);
  };
  if (consistent_detections < 1) return fail("consistent_detections must be >= 1", consistent_detections);
  if (detection_window_keyframes < 1)
    return fail("detection_window_keyframes must be >= 1", detection_window_keyframes);
  if (!(consistent_position_m >= 0)) return fail("consistent_position_m must be >= 0", consistent_position_m);
  if (!(consistent_yaw_deg >= 0)) return fail("consistent_yaw_deg must be >= 0", consistent_yaw_deg);
  return true;
}

DetectionConsistency::DetectionConsistency(const DetectionConsistencyOptions& options) : options_(options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
}

void DetectionConsistency::forget_old() {
  const auto window = static_cast<std::uint64_t>(options_.detection_window_keyframes);
  while (!recent_.empty() && recent_.front().keyframe + window < keyframe_) recent_.pop_front();
}

void DetectionConsistency::miss() {
  ++keyframe_;
  forget_old();
}

bool DetectionConsistency::detect(const Eigen::Isometry3d& T_WS_estimate,
                                  const Eigen::Isometry3d& T_WS_measured) {
  forget_old();
  int agreeing = 1;
  for (const Detection& d : recent_) {
    const Eigen::Isometry3d predicted = d.correction * T_WS_estimate;
    const double apart_m = (predicted.translation() - T_WS_measured.translation()).norm();
    const double turned_deg =
        std::abs(vio::yaw_of(predicted.linear() * T_WS_measured.linear().transpose())) * 180 / M_PI;
    agreeing += apart_m <= options_.consistent_position_m && turned_deg <= options_.consistent_yaw_deg;
  }
  recent_.push_back({keyframe_++, T_WS_measured * T_WS_estimate.inverse()});
  if (agreeing < options_.consistent_detections) return false;
  recent_.clear();
  return true;
}

}  // namespace canopy::estimator::slam
