// Trajectories for evaluation: reading TUM, EuRoC and KITTI files, associating two
// trajectories by timestamp the way evo does, Umeyama alignment (SE(3) or Sim(3)),
// and the absolute position error (APE / ATE) statistics.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace canopy::eval {

struct Trajectory {
  std::vector<double> stamps;  // [s]; KITTI files have none: the line index
  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Quaterniond> orientations;
  std::size_t size() const { return positions.size(); }
};

enum class Format { tum, euroc, kitti };

// Throws std::invalid_argument naming the file and line of anything malformed.
Trajectory read_trajectory(const std::string& path, Format format);
Format parse_format(const std::string& name);  // tum | euroc | kitti; throws otherwise

// Pairs (i in a, j in b): like evo, for every pose of the shorter trajectory the pose
// of the longer one nearest in time, kept when within max_dt.
std::vector<std::pair<std::size_t, std::size_t>> associate(const Trajectory& a, const Trajectory& b,
                                                           double max_dt);

enum class Alignment { none, se3, sim3 };
Alignment parse_alignment(const std::string& name);  // none | se3 | sim3

// The similarity (scale 1 unless Sim(3)) minimising Σ |ref_i − (s R est_i + t)|²
// (Umeyama 1991).
struct Similarity {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double scale = 1;
  Eigen::Vector3d operator()(const Eigen::Vector3d& p) const { return scale * (rotation * p) + translation; }
};
Similarity umeyama(const std::vector<Eigen::Vector3d>& est, const std::vector<Eigen::Vector3d>& ref,
                   bool with_scale);

struct ErrorStatistics {
  double rmse = 0, mean = 0, median = 0, max = 0;
  std::size_t n = 0;
};

// Absolute position error of `est` against `ref` after association and alignment.
// Throws std::invalid_argument when fewer than 3 pairs associate.
ErrorStatistics absolute_position_error(const Trajectory& ref, const Trajectory& est, Alignment alignment,
                                        double max_dt);

}  // namespace canopy::eval
