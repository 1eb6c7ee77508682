#include "canopy/mission/mission.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace canopy::mission {

bool LawnmowerOptions::IsValid(std::string* error) const {
  if (!(length_m > 0)) return invalid(error, "LawnmowerOptions: length_m must be > 0, got ", length_m);
  if (!(width_m >= 0)) return invalid(error, "LawnmowerOptions: width_m must be >= 0, got ", width_m);
  if (!(lane_spacing_m > 0))
    return invalid(error, "LawnmowerOptions: lane_spacing_m must be > 0, got ", lane_spacing_m);
  if (!std::isfinite(origin_x_m) || !std::isfinite(origin_y_m) || !std::isfinite(altitude_m))
    return invalid(error, "LawnmowerOptions: origin and altitude must be finite, got (", origin_x_m, ", ",
                   origin_y_m, ") and ", altitude_m);
  return true;
}

std::vector<Eigen::Vector3d> lawnmower(const LawnmowerOptions& o) {
  std::string error;
  if (!o.IsValid(&error)) throw std::invalid_argument(error);
  const int lanes = static_cast<int>(std::floor(o.width_m / o.lane_spacing_m + 1e-9)) + 1;
  std::vector<Eigen::Vector3d> goals;
  for (int lane = 0; lane < lanes; ++lane) {
    const double y = o.origin_y_m + lane * o.lane_spacing_m;
    const double x0 = o.origin_x_m, x1 = o.origin_x_m + o.length_m;
    const bool forward = lane % 2 == 0;
    if (lane > 0) goals.emplace_back(forward ? x0 : x1, y, o.altitude_m);
    goals.emplace_back(forward ? x1 : x0, y, o.altitude_m);
  }
  return goals;
}

double goal_heading(const std::vector<Eigen::Vector3d>& goals, std::size_t index,
                    const Eigen::Vector3d& position) {
  const Eigen::Vector3d& goal = goals.at(index);
  const Eigen::Vector3d way = index + 1 < goals.size() ? goals[index + 1] - goal
                              : index > 0              ? goal - goals[index - 1]
                                                       : goal - position;
  return way.head<2>().norm() > 1e-6 ? std::atan2(way.y(), way.x()) : 0.0;
}

std::vector<Eigen::Vector3d> lawnmower_modified(const LawnmowerOptions& o) {
  const std::vector<Eigen::Vector3d> plain = lawnmower(o);
  std::vector<Eigen::Vector3d> goals;
  // plain = end of lane 0, then (start, end) of every further lane.
  goals.push_back(plain[0]);
  for (std::size_t i = 1; i + 1 < plain.size(); i += 2) {
    goals.push_back(plain[i]);
    goals.push_back(plain[i + 1]);
    const double mid_x = o.origin_x_m + 0.5 * o.length_m;
    goals.emplace_back(mid_x, plain[i].y() - o.lane_spacing_m, o.altitude_m);  // back over the previous lane
  }
  return goals;
}

bool OutAndBackOptions::IsValid(std::string* error) const {
  if (!(distance_m > 0)) return invalid(error, "OutAndBackOptions: distance_m must be > 0, got ", distance_m);
  if (legs < 1) return invalid(error, "OutAndBackOptions: legs must be >= 1, got ", legs);
  if (!(spacing_m > 0)) return invalid(error, "OutAndBackOptions: spacing_m must be > 0, got ", spacing_m);
  if (!std::isfinite(origin_x_m) || !std::isfinite(origin_y_m) || !std::isfinite(altitude_m) ||
      !std::isfinite(heading_rad))
    return invalid(error, "OutAndBackOptions: origin, heading and altitude must be finite, got (", origin_x_m,
                   ", ", origin_y_m, "), ", heading_rad, " and ", altitude_m);
  return true;
}

std::vector<Eigen::Vector3d> out_and_back(const OutAndBackOptions& o) {
  std::string error;
  if (!o.IsValid(&error)) throw std::invalid_argument(error);
  const Eigen::Vector3d origin(o.origin_x_m, o.origin_y_m, o.altitude_m);
  const Eigen::Vector3d far =
      origin + o.distance_m * Eigen::Vector3d(std::cos(o.heading_rad), std::sin(o.heading_rad), 0);
  const int pieces = static_cast<int>(std::ceil(o.distance_m / o.spacing_m - 1e-9));
  std::vector<Eigen::Vector3d> goals;
  for (int leg = 0; leg < o.legs; ++leg) {
    const bool out = leg % 2 == 0;
    for (int k = 1; k <= pieces; ++k) {
      const double f = static_cast<double>(k) / pieces;
      goals.push_back(out ? origin + f * (far - origin) : far + f * (origin - far));
    }
  }
  return goals;
}

bool MissionOptions::IsValid(std::string* error) const {
  if (!(tolerance_m > 0)) return invalid(error, "MissionOptions: tolerance_m must be > 0, got ", tolerance_m);
  if (!(pass_radius_m >= 0))
    return invalid(error, "MissionOptions: pass_radius_m must be >= 0, got ", pass_radius_m);
  if (!(goal_timeout_s > 0))
    return invalid(error, "MissionOptions: goal_timeout_s must be > 0, got ", goal_timeout_s);
  return true;
}

MissionTracker::MissionTracker(std::vector<Eigen::Vector3d> goals, const MissionOptions& options)
    : goals_(std::move(goals)), options_(options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  if (goals_.empty()) throw std::invalid_argument("MissionTracker: a mission needs at least one goal");
  for (std::size_t i = 0; i < goals_.size(); ++i) {
    if (!goals_[i].allFinite())
      throw std::invalid_argument("MissionTracker: goal " + std::to_string(i) +
                                  " has a non-finite coordinate");
  }
}

MissionProgress MissionTracker::progress(bool changed, std::string message) const {
  MissionProgress p;
  p.state = state_;
  p.goal = std::min(index_, goals_.size() - 1);
  p.reached = reached_;
  p.total = goals_.size();
  p.goal_changed = changed;
  p.message = state_ == MissionState::running ? std::move(message) : end_message_;
  return p;
}

void MissionTracker::next_goal(double now_s) {
  ++index_;
  goal_since_s_ = now_s;
  if (index_ < goals_.size()) return;
  std::ostringstream m;
  m << reached_ << " of " << goals_.size() << " goals reached";
  if (skipped_ > 0) m << ", " << skipped_ << " timed out";
  state_ = skipped_ == 0 ? MissionState::completed : MissionState::failed;
  end_message_ = m.str();
}

MissionProgress MissionTracker::update(double now_s, const Eigen::Vector3d& position,
                                       std::uint32_t collisions) {
  if (state_ != MissionState::running) return progress(false, {});
  if (collisions > 0) {
    state_ = MissionState::failed;
    end_message_ = "collision (" + std::to_string(collisions) +
                   " reported by the simulator) on the way to goal " + std::to_string(index_);
    return progress(false, {});
  }
  if (!started_) {
    started_ = true;
    goal_since_s_ = now_s;
    return progress(true, "goal 0");
  }
  const bool last = index_ + 1 == goals_.size();
  const double radius = last ? options_.tolerance_m : std::max(options_.pass_radius_m, options_.tolerance_m);
  if (position.allFinite() && (position - goals_[index_]).norm() <= radius) {
    ++reached_;
    const std::string message = "goal " + std::to_string(index_) + " reached";
    next_goal(now_s);
    return progress(state_ == MissionState::running, message);
  }
  if (now_s - goal_since_s_ > options_.goal_timeout_s) {
    const std::string message = "goal " + std::to_string(index_) + " timed out";
    if (options_.on_timeout == OnTimeout::fail) {
      state_ = MissionState::failed;
      end_message_ = message + " after " + std::to_string(options_.goal_timeout_s) + " s";
      return progress(false, {});
    }
    ++skipped_;
    next_goal(now_s);
    return progress(state_ == MissionState::running, message);
  }
  return progress(false, {});
}

}  // namespace canopy::mission
