// What makes estimator.vislam's `mode: slam`: the odometry's keyframes handed to a
// LoopCloser as they are made and kept up to date while the window refines them; an
// accepted loop moves the window rigidly to where the closed-form correction put its
// newest keyframe, and the frame's update then carries every state that moved — the
// window's and the past keyframes' — and the loop edge, so that the submaps anchored to
// those keyframes move with them.
#pragma once

#include <map>
#include <optional>

#include "canopy/estimator/slam/loop_closer.hpp"
#include "canopy/estimator/vio/visual_inertial_odometry.hpp"

namespace canopy::estimator::slam {

class SlamBackend {
 public:
  // Throws std::invalid_argument on invalid options or camera (see LoopCloser).
  SlamBackend(const LoopCloserOptions& options, Vocabulary vocabulary, const vio::StereoCamera& camera,
              const Eigen::Isometry3d& T_SC);

  // After `vio` produced `update`: the closure of this frame's keyframe, if any. An
  // accepted one has moved `vio`'s window and rewritten `update` (latest and changed
  // states moved, the past keyframes it moved appended to `changed`, the loop edge
  // appended to `covisibility`). `timings`, when given, gets the stages' times when the
  // frame's keyframe was handed to the loop closer.
  std::optional<LoopClosure> process(vio::VisualInertialOdometry& vio, vio::VioUpdate& update,
                                     std::optional<LoopClosingTimings>* timings = nullptr);

  const LoopCloser& loop_closer() const { return closer_; }

 private:
  LoopCloser closer_;
  std::map<std::uint64_t, vio::VioState> keyframes_;  // the last estimate of every keyframe
};

}  // namespace canopy::estimator::slam
