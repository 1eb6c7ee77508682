// When verified place detections are a loop: a single verification is how false loops get
// in, so a loop needs several detections, close together in time, that agree on the
// correction they make — where each one puts the current keyframe, compared in the yaw and
// position a loop corrects. Two true detections a second apart measure the same drift;
// two wrong ones agree only by chance. A detection may follow the previous one after
// keyframes that verified nothing: a revisit across the first pass, or in a turn, sees
// the old place only now and then.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <deque>
#include <string>

#include "canopy/fields.hpp"

namespace canopy::estimator::slam {

struct DetectionConsistencyOptions {
  int consistent_detections = 2;        // agreeing detections a loop needs
  int detection_window_keyframes = 10;  // how many keyframes back a detection counts
  // Two detections agree when their corrections put the newer keyframe this close.
  double consistent_position_m = 0.2;
  double consistent_yaw_deg = 1.5;
  bool IsValid(std::string* error) const;
  template <class Visit>
  void visit_fields(Visit&& visit) {
    visit(field("consistent_detections", consistent_detections, "loop: agreeing verified detections needed",
                Bounds::range(1, 10)));
    visit(field("detection_window_keyframes", detection_window_keyframes,
                "loop: keyframes within which detections must agree", Bounds::range(1, 1000)));
    visit(field("consistent_position_m", consistent_position_m,
                "loop: detections agree when they place the keyframe this close [m]", Bounds::range(0, 100)));
    visit(field("consistent_yaw_deg", consistent_yaw_deg,
                "loop: detections agree when they turn the keyframe this close [deg]",
                Bounds::range(0, 180)));
  }
};

class DetectionConsistency {
 public:
  // Throws std::invalid_argument on invalid options.
  explicit DetectionConsistency(const DetectionConsistencyOptions& options);

  // The next keyframe verified no place.
  void miss();
  // The next keyframe verified a place: it is estimated at `T_WS_estimate`, the
  // verification puts it at `T_WS_measured`. True when this detection and enough recent
  // ones agree: a loop (the detections are then forgotten).
  bool detect(const Eigen::Isometry3d& T_WS_estimate, const Eigen::Isometry3d& T_WS_measured);

 private:
  struct Detection {
    std::uint64_t keyframe = 0;
    Eigen::Isometry3d correction = Eigen::Isometry3d::Identity();  // measured ∘ estimate⁻¹ in W
  };
  void forget_old();

  DetectionConsistencyOptions options_;
  std::uint64_t keyframe_ = 0;  // of the next keyframe
  std::deque<Detection> recent_;
};

}  // namespace canopy::estimator::slam
