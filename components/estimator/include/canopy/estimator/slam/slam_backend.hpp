// What makes estimator.vislam's `mode: slam`: the odometry's keyframes handed to a
// LoopCloser as they are made and kept up to date while the window refines them; an
// accepted loop moves the window rigidly to where the closed-form correction put its
// newest keyframe, and the frame's update then carries every state that moved — the
// window's and the past keyframes' — and the loop edge, so that the submaps anchored to
// those keyframes move with them.
//
// Every accepted loop is also kept as an edge of the keyframes' pose graph, beside the
// odometry's relative motion between consecutive keyframes, and the graph is handed out
// to be optimised in the background (pose_graph.hpp). Its solution is merged at a later
// frame: the keyframes that left the window take their optimised poses, and the window —
// with whatever was added since the graph was taken — follows the correction of the
// newest keyframe the graph had, rigidly.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "canopy/estimator/slam/loop_closer.hpp"
#include "canopy/estimator/slam/pose_graph.hpp"
#include "canopy/estimator/vio/visual_inertial_odometry.hpp"

namespace canopy::estimator::slam {

// A pose graph taken to be optimised, and what it needs to be merged.
struct BackgroundSolve {
  PoseGraph graph;
  std::size_t loops = 0;  // the loops accepted when it was taken
};

struct MergeReport {
  bool merged = false;
  std::string why_not;        // refused or superseded, in words
  std::size_t moved = 0;      // states moved (the window's and the past keyframes')
  double newest_moved_m = 0;  // the correction of the graph's newest keyframe
  double newest_turned_deg = 0;
};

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

  // The pose graph to optimise when a loop was accepted since the last one was taken.
  std::optional<BackgroundSolve> take_pose_graph();
  // Merges the solution of a graph taken before into `vio` and `update` (the frame's, after
  // process): the states it moved appended to `changed`, as process does. A solution that
  // was refused is not merged and its worst loop leaves the graph; one taken before the
  // last accepted loop is superseded (the graph taken after that loop follows).
  MergeReport merge(const BackgroundSolve& solve, const PoseGraphSolution& solution,
                    vio::VisualInertialOdometry& vio, vio::VioUpdate& update);

  const LoopCloser& loop_closer() const { return closer_; }

 private:
  // Records the odometry's relative motion between consecutive keyframes, as the window
  // last estimated it (both ends in one update), else from the poses kept.
  void record_odometry(const vio::VioUpdate& update);
  // Moves `vio`'s window and the update's states rigidly; the ids of those states.
  std::set<std::uint64_t> move_window(vio::VisualInertialOdometry& vio, vio::VioUpdate& update,
                                      const Eigen::Isometry3d& T_WnewW);
  // A keyframe outside the window to T_WS (its velocity turned with it), added to the update.
  void move_past_keyframe(std::uint64_t id, const Eigen::Isometry3d& T_WS, vio::VioUpdate& update);

  LoopCloser closer_;
  std::map<std::uint64_t, vio::VioState> keyframes_;  // the last estimate of every keyframe
  std::map<std::uint64_t, PoseGraphEdge> odometry_;   // by the later keyframe's id
  std::vector<PoseGraphEdge> loops_;
  std::size_t loops_taken_ = 0;  // loops_ in the last graph taken
};

}  // namespace canopy::estimator::slam
