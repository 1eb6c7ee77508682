// Missions: goal sequences in the estimator's world frame W, and the bookkeeping of
// flying them — a goal is reached when the estimated position is within tolerance,
// each goal has a timeout, a collision ends the mission as failed.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace canopy::mission {

struct LawnmowerOptions {
  double origin_x_m = 0, origin_y_m = 0;  // where the first lane starts
  double length_m = 40;                   // along x (the lanes)
  double width_m = 20;                    // along y (across the lanes)
  double lane_spacing_m = 10;
  double altitude_m = 1.5;
  bool IsValid(std::string* error) const;
};

// Lanes along x, alternating direction, `lane_spacing_m` apart across y: the start
// and end of every lane.
std::vector<Eigen::Vector3d> lawnmower(const LawnmowerOptions& options);
// The paper's variant that revisits mapped areas to trigger loop closures: after each
// lane from the second on, back to the middle of the previous lane, then on.
std::vector<Eigen::Vector3d> lawnmower_modified(const LawnmowerOptions& options);

struct OutAndBackOptions {
  double origin_x_m = 0, origin_y_m = 0;
  double distance_m = 80;  // the paper's anchoring benchmark: 80 m out, back, out again
  double heading_rad = 0;  // direction of "out" in W
  double altitude_m = 1.5;
  int legs = 3;           // out, back, out
  double spacing_m = 20;  // intermediate goals at most this far apart
  bool IsValid(std::string* error) const;
};

std::vector<Eigen::Vector3d> out_and_back(const OutAndBackOptions& options);

struct MissionOptions {
  double tolerance_m = 1.0;       // a goal is reached within this distance
  double goal_timeout_s = 120.0;  // per goal
  bool skip_on_timeout = true;    // go on with the next goal (the mission then fails at the end)
  bool IsValid(std::string* error) const;
};

enum class MissionState : std::uint8_t { running = 0, completed = 1, failed = 2 };

struct MissionProgress {
  MissionState state = MissionState::running;
  std::size_t goal = 0;     // index of the current goal
  std::size_t reached = 0;  // goals reached so far
  std::size_t total = 0;
  bool goal_changed = false;  // a new current goal since the last update (also the first)
  std::string message;        // why it ended, or what just happened
};

class MissionTracker {
 public:
  // Throws std::invalid_argument for no goals, non-finite goals or invalid options.
  MissionTracker(std::vector<Eigen::Vector3d> goals, const MissionOptions& options);

  MissionProgress update(double now_s, const Eigen::Vector3d& position, std::uint32_t collisions);

 private:
  MissionProgress progress(bool changed, std::string message) const;
  void next_goal(double now_s);

  std::vector<Eigen::Vector3d> goals_;
  MissionOptions options_;
  std::size_t index_ = 0, reached_ = 0, skipped_ = 0;
  double goal_since_s_ = 0;
  bool started_ = false;
  MissionState state_ = MissionState::running;
  std::string end_message_;
};

}  // namespace canopy::mission
