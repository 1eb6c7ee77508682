// Stereo visual-inertial odometry, OKVIS2-like (Leutenegger 2022): per frame, IMU
// prediction, keypoint detection and stereo matching, IMU-guided temporal matching of
// the window's landmarks, RANSAC arbitrated by the prediction, the keyframe decision by
// visual overlap, then a bounded Ceres optimisation of a sliding window of the last
// `imu_frames` frames and `keyframes` keyframes with reprojection and IMU errors; new
// landmarks are triangulated from stereo at keyframes, and the window slides.
//
// Leaving the window: a frame that is not a keyframe leaves its IMU samples to a factor
// re-integrated between its neighbours, so IMU errors chain the whole window. The oldest
// keyframe leaving becomes a pose-graph frame (OKVIS2's scheme): it keeps its speed,
// biases and IMU factor to its successor, so the IMU chain runs on through the pose graph,
// and its co-observations with the window's keyframe it shares most landmarks with are
// marginalised into a relative-pose edge where there are enough of them. The last
// `window.pose_graph_frames` (6) such frames stay in the optimisation; the oldest passes
// its bias estimate on as a prior to the next and is the gauge (position and yaw held,
// roll and pitch loose) from when it became the oldest. A keyframe with neither an IMU
// factor nor an edge to the window cuts the chain (the pose graph starts again from the
// window). With 0 pose-graph frames the gauge is the window's oldest keyframe. Six frames
// with the IMU chain gave the lowest ATE of the variants on simulated flights of three
// forests (issue 18's note).
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "canopy/estimator/vio/imu_initialisation.hpp"
#include "canopy/estimator/vio/imu_preintegration.hpp"
#include "canopy/estimator/vio/stereo_frontend.hpp"

#include "canopy/fields.hpp"

namespace canopy::estimator::vio {

struct VioOptions {
  StereoCamera camera;
  Eigen::Isometry3d T_SC = Eigen::Isometry3d::Identity();  // camera 1 in S
  ImuNoiseParameters imu;
  FrontendOptions frontend;
  InitialisationOptions initialisation;
  double gravity_mps2 = 9.81;
  // Where the first state is in W (VIO cannot observe it; e.g. the take-off point's height).
  Eigen::Vector3d initial_position = Eigen::Vector3d::Zero();
  int keyframes = 5;                  // M (OKVIS2 EuRoC default)
  int imu_frames = 3;                 // T
  int pose_graph_frames = 6;          // past keyframes kept, tied by IMU factors and edges
  int pose_graph_min_landmarks = 10;  // co-observations an edge needs
  double max_imu_factor_s = 5.0;      // longer gaps between window states get no IMU error
  double keyframe_overlap = 0.6;
  double match_radius_px = 15;  // around the IMU-predicted projection
  // Best / second-best descriptor distance of a landmark's match. Bark streaks repeat
  // along their length: at the stereo matcher's 0.9, ambiguous keypoints along a streak
  // matched, nearest the prediction, and confirmed its drift.
  double match_ratio = 0.6;
  double lost_match_radius_px = 40;  // after a lost frame
  int max_hamming = 60;
  double min_projection_depth_m = 0.1;  // landmarks nearer the predicted camera are not matched
  double ransac_threshold_px = 3.0;
  int ransac_iterations = 100;
  double ransac_confidence = 0.99;
  double max_prediction_disagreement_m = 0.5;     // RANSAC pose vs IMU prediction
  double max_prediction_disagreement_rad = 0.17;  // 10°
  double outlier_threshold_px = 5.0;              // observations dropped after the optimisation
  int min_tracked = 12;                           // fewer inliers: lost
  int good_tracked = 60;                          // quality 1 from here
  double min_landmark_depth_m = 0.2;  // triangulated from stereo at keyframes, within these depths
  double max_landmark_depth_m = 25;
  double reprojection_sigma_px = 1.0;
  // The first state's bias prior (OKVIS2's sigma_bg, sigma_ba, about 0): the gyroscope's
  // from a static start is the mean rate, as good as its samples (at least the pass-on
  // sigma below); the accelerometer's is not observable at rest.
  double initial_gyro_bias_sigma = 0.01;  // [rad/s] moving start
  double initial_accel_bias_sigma = 0.1;  // [m/s²]
  // The prior passed on to the window's oldest state when the oldest keyframe leaves
  // (gyroscope: about the static initialisation's uncertainty, noise density / √0.5 s).
  double gyro_bias_prior_sigma = 2e-4;   // [rad/s]
  double accel_bias_prior_sigma = 1e-2;  // [m/s²]
  int max_iterations = 6;
  double max_optimisation_time_s = 0.04;  // wall-clock budget; 0: iterations only (repeatable runs)
  bool IsValid(std::string* error) const;
  bool SettingsValid(std::string* error) const;  // all but the camera (known from the first frame)
  // The tunable ones, as estimator.vislam's parameters (the IMU's under imu.).
  template <class Visit>
  void visit_fields(Visit&& visit) {
    visit(field("initial_position", initial_position,
                "the first state's position in W [m] (VIO cannot observe it: e.g. the simulator's start)",
                Bounds::range(-1e6, 1e6)));
    visit(field("window.keyframes", keyframes, "keyframes M in the window", Bounds::range(2, 50)));
    visit(field("window.imu_frames", imu_frames, "most recent frames T in the window", Bounds::range(2, 50)));
    visit(field("window.pose_graph_frames", pose_graph_frames,
                "keyframes that left the window kept in the optimisation, tied by IMU factors and "
                "relative-pose edges (0: none)",
                Bounds::range(0, 100)));
    visit(field("keyframe_overlap", keyframe_overlap,
                "a new keyframe when matches cover less than this share of the image",
                Bounds::range(0.05, 0.95)));
    visit(field("frontend.max_keypoints", frontend.max_keypoints, "ORB keypoints per image",
                Bounds::range(50, 10000)));
    visit(field("frontend.fast_threshold", frontend.fast_threshold, "FAST corner threshold",
                Bounds::range(1, 255)));
    visit(field("frontend.pyramid_levels", frontend.pyramid_levels,
                "ORB pyramid levels (0: 3 from 480 px wide, else 1)", Bounds::range(0, 8)));
    visit(field("match_ratio", match_ratio,
                "a landmark's match needs best < ratio x second-best descriptor distance",
                Bounds::range(0.1, 1)));
    visit(field("frontend.min_corner_ratio", frontend.min_corner_ratio,
                "keypoints whose gradients' eigenvalue ratio is below this are edges: not tracked, only "
                "describing the place (0: all are corners)",
                Bounds::range(0, 1)));
    visit(field("optimisation.max_iterations", max_iterations, "Ceres iterations per frame",
                Bounds::range(1, 100)));
    visit(field("initial_bias.gyro_sigma", initial_gyro_bias_sigma,
                "the first state's gyroscope-bias prior about 0 when the start is moving [rad/s] (OKVIS2's "
                "sigma_bg)",
                Bounds::range(1e-8, 1)));
    visit(field("initial_bias.accel_sigma", initial_accel_bias_sigma,
                "the first state's accelerometer-bias prior about 0 [m/s^2] (OKVIS2's sigma_ba)",
                Bounds::range(1e-6, 10)));
    visit(field("window.gyro_bias_prior_sigma", gyro_bias_prior_sigma,
                "gyroscope-bias prior the oldest state passes on when it leaves the window [rad/s]",
                Bounds::range(1e-8, 1)));
    visit(field("window.accel_bias_prior_sigma", accel_bias_prior_sigma,
                "accelerometer-bias prior the oldest state passes on when it leaves the window [m/s^2]",
                Bounds::range(1e-6, 10)));
    visit(field("optimisation.max_time_s", max_optimisation_time_s,
                "wall-clock budget of one optimisation [s] (0: iterations only, repeatable in lockstep)",
                Bounds::range(0, 10)));
  }
};

enum class TrackingStatus { kInitialising, kTracking, kLost };

struct VioState {
  std::uint64_t id = 0;
  std::int64_t stamp_ns = 0;
  Eigen::Isometry3d T_WS = Eigen::Isometry3d::Identity();
  Eigen::Vector3d velocity_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero(), accel_bias = Eigen::Vector3d::Zero();
  bool keyframe = false;
};

struct VioCovisibility {
  std::uint64_t from_id, to_id;
  std::uint32_t shared_landmarks;
};

struct FrameTimings {
  double detect_ms = 0, match_ms = 0, optimise_ms = 0, total_ms = 0;
};

struct VioUpdate {
  TrackingStatus status = TrackingStatus::kInitialising;
  float tracking_quality = 0;
  VioState latest;
  // Every state in the window and its pose graph (all re-optimised), incl. latest, by id.
  std::vector<VioState> changed;
  // Among the window's keyframes, and the pose graph's edges (shared: the edge's landmarks).
  std::vector<VioCovisibility> covisibility;
  // When the latest state is a new keyframe: its keypoints with their stereo matches
  // (what a loop closer keeps of it); empty otherwise.
  std::vector<Keypoint> keyframe_keypoints;
  FrameTimings timings;
  int keypoints = 0, stereo_matches = 0, tracked = 0, landmarks = 0;
};

// Counters of everything rejected or unusual, for logs and statistics.
struct VioCounters {
  std::uint64_t frames = 0, keyframes = 0;
  std::uint64_t imu_samples = 0, imu_non_finite = 0, imu_out_of_order = 0, imu_gaps = 0;
  std::uint64_t frames_out_of_order = 0, frames_before_initialisation = 0, frames_without_imu = 0;
  std::uint64_t lost_frames = 0, recoveries = 0, rejected_consensus = 0;
  bool moving_initialisation = false;
};

class VisualInertialOdometry {
 public:
  explicit VisualInertialOdometry(const VioOptions& options);  // options must be valid
  ~VisualInertialOdometry();
  VisualInertialOdometry(const VisualInertialOdometry&) = delete;
  VisualInertialOdometry& operator=(const VisualInertialOdometry&) = delete;

  // False (and counted) for a non-finite or out-of-order sample.
  bool add_imu(const ImuMeasurement& sample);
  // One rectified stereo frame; nothing while initialising (waiting for IMU) or when the
  // frame is out of order (both counted).
  std::optional<VioUpdate> add_frame(std::int64_t stamp_ns, const GrayImage& left, const GrayImage& right);
  // The latest optimised state propagated with the IMU samples since, up to the newest one.
  std::optional<VioState> propagated() const;
  // Whether IMU samples reach the given time (a frame can then be processed without holding).
  bool imu_covers(std::int64_t stamp_ns) const;
  // Moves the whole window rigidly by T_W'W — states, velocities, landmarks, the pose
  // graph, the gauge and the propagated state — as a loop closure corrects where it is in W; what the
  // window knows of itself stays as it was.
  void move_window(const Eigen::Isometry3d& T_WnewW);

  const VioCounters& counters() const { return counters_; }
  const VioOptions& options() const { return options_; }

 private:
  struct Impl;
  VioOptions options_;
  VioCounters counters_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace canopy::estimator::vio
