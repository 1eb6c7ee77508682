// The sliding window's data (states, landmarks, observations, pose-graph frames) and its
// optimisation: reprojection errors (robust) of every landmark seen by at least two
// views, IMU errors between consecutive states of the pose graph (keyframes that left the
// window) and the window (keyframes and the most recent frames), a prior on the biases of
// the oldest state, relative-pose errors between pose-graph frames and the keyframes they
// were covisible with, and a gauge prior on the oldest frame of them all.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <optional>
#include <unordered_map>
#include <vector>

#include "canopy/estimator/slam/relative_pose_edge.hpp"
#include "canopy/estimator/vio/imu_preintegration.hpp"
#include "canopy/estimator/vio/stereo_frontend.hpp"

namespace canopy::estimator::vio {

struct WindowState {
  std::uint64_t id = 0;
  std::int64_t stamp_ns = 0;
  double pose[7] = {0, 0, 0, 0, 0, 0, 1};  // p_WS, q_WS (x y z w)
  double speed_bias[9] = {};               // v_W, b_g, b_a
  bool keyframe = false;
  std::optional<ImuPreintegration> from_previous;  // IMU factor from the previous state in the window

  Eigen::Isometry3d T_WS() const;
  void set_T_WS(const Eigen::Isometry3d& T);
  Eigen::Map<Eigen::Vector3d> velocity() { return Eigen::Map<Eigen::Vector3d>(speed_bias); }
  Eigen::Vector3d velocity() const { return Eigen::Vector3d(speed_bias[0], speed_bias[1], speed_bias[2]); }
  Eigen::Vector3d gyro_bias() const { return Eigen::Vector3d(speed_bias[3], speed_bias[4], speed_bias[5]); }
  Eigen::Vector3d accel_bias() const { return Eigen::Vector3d(speed_bias[6], speed_bias[7], speed_bias[8]); }
};

struct Observation {
  std::uint64_t state_id = 0;
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();
  double right_u = -1;  // < 0: seen by the left camera only
};

struct Landmark {
  std::uint64_t id = 0;
  double p_W[3] = {};
  Descriptor descriptor{};  // of its latest observation, for matching
  std::vector<Observation> observations;
  Eigen::Vector3d position() const { return Eigen::Vector3d(p_W[0], p_W[1], p_W[2]); }
};

// A keyframe leaving the window (`from`) and the window's keyframe it shared most
// landmarks with: how many, and what they said about its relative pose where they were
// enough for an edge.
struct PoseGraphEdge {
  std::uint64_t from = 0, to = 0;
  std::uint32_t shared_landmarks = 0;
  std::optional<slam::RelativePoseEdge> relative_pose;
};

// (b − mean) / sigma per component, gyroscope then accelerometer.
struct BiasPrior {
  std::uint64_t state_id = 0;
  Eigen::Matrix<double, 6, 1> mean = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 1> sigma = Eigen::Matrix<double, 6, 1>::Ones();
};

struct Window {
  std::map<std::uint64_t, WindowState> states;  // by id = time order
  std::unordered_map<std::uint64_t, Landmark> landmarks;
  // Keyframes that left the window, with their speeds and biases, tied to each other and to
  // the window by their IMU factors (one chain, pose graph then window) and by the
  // relative poses of `edges`.
  std::map<std::uint64_t, WindowState> pose_graph;
  std::vector<PoseGraphEdge> edges;
  // Prior on the biases of the oldest state (of the pose graph, else the window): the
  // initial prior on the first state, then what the window knew of them.
  std::optional<BiasPrior> bias_prior;
  // The gauge: the oldest frame's pose (of the pose graph, else the oldest keyframe) when
  // it became the oldest. Position and yaw are held (unobservable); roll and pitch only
  // loosely, so the IMU can still correct them.
  std::optional<std::pair<std::uint64_t, Eigen::Isometry3d>> gauge;
  // A state of the window or of the pose graph by id (nullptr when neither has it).
  WindowState* find_pose(std::uint64_t id);
};

struct WindowOptimisationOptions {
  StereoCamera camera;
  Eigen::Isometry3d T_SC = Eigen::Isometry3d::Identity();  // camera 1 in S
  Eigen::Vector3d gravity_W = Eigen::Vector3d(0, 0, -9.81);
  double reprojection_sigma_px = 1.0;
  double robust_loss_px = 2.0;           // Cauchy scale
  double gauge_roll_pitch_sigma = 0.02;  // [rad]
  int max_iterations = 6;
  double max_time_s = 0.04;  // 0: iterations only (repeatable)
};

struct WindowOptimisationResult {
  int residual_blocks = 0;
  int iterations = 0;
  double initial_cost = 0, final_cost = 0;
};

WindowOptimisationResult optimise_window(Window& window, const WindowOptimisationOptions& options);

// Reprojection error [px] of one observation (largest of the left and right cameras).
double reprojection_error_px(const Window& window, const Landmark& landmark, const Observation& observation,
                             const WindowOptimisationOptions& options);

}  // namespace canopy::estimator::vio
