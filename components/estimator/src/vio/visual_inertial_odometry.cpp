#include "canopy/estimator/vio/visual_inertial_odometry.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <iterator>
#include <limits>
#include <map>
#include <opencv2/calib3d.hpp>
#include <set>

#include "canopy/estimator/vio/so3.hpp"
#include "sliding_window.hpp"

namespace canopy::estimator::vio {

bool VioOptions::IsValid(std::string* error) const {
  std::string why;
  if (!camera.IsValid(&why)) {
    if (error) *error = "camera: " + why;
    return false;
  }
  return SettingsValid(error);
}

bool VioOptions::SettingsValid(std::string* error) const {
  const auto fail = [error](const auto&... parts) { return invalid(error, parts...); };
  std::string why;
  if (!imu.IsValid(&why)) return fail("imu: ", why);
  if (!frontend.IsValid(&why)) return fail("frontend: ", why);
  if (!initialisation.IsValid(&why)) return fail("initialisation: ", why);
  if (!(gravity_mps2 > 0)) return fail("gravity_mps2 must be > 0, got ", gravity_mps2);
  if (!initial_position.allFinite())
    return fail("initial_position must be finite, got ", initial_position.transpose());
  if (keyframes < 2) return fail("keyframes must be >= 2, got ", keyframes);
  if (imu_frames < 2) return fail("imu_frames must be >= 2, got ", imu_frames);
  if (pose_graph_frames < 0) return fail("pose_graph_frames must be >= 0, got ", pose_graph_frames);
  if (pose_graph_min_landmarks < 3)
    return fail("pose_graph_min_landmarks must be >= 3, got ", pose_graph_min_landmarks);
  if (!(keyframe_overlap > 0 && keyframe_overlap < 1))
    return fail("keyframe_overlap must be in (0, 1), got ", keyframe_overlap);
  if (!(match_radius_px > 0 && lost_match_radius_px >= match_radius_px))
    return fail("match radii must satisfy 0 < match_radius_px <= lost_match_radius_px, got ", match_radius_px,
                " and ", lost_match_radius_px);
  if (max_hamming < 1 || max_hamming > 256) return fail("max_hamming must be in [1, 256], got ", max_hamming);
  if (!(ransac_threshold_px > 0)) return fail("ransac_threshold_px must be > 0, got ", ransac_threshold_px);
  if (!(match_ratio > 0 && match_ratio <= 1)) return fail("match_ratio must be in (0, 1], got ", match_ratio);
  if (!(outlier_threshold_px > 0))
    return fail("outlier_threshold_px must be > 0, got ", outlier_threshold_px);
  if (min_tracked < 6 || good_tracked < min_tracked)
    return fail("need 6 <= min_tracked <= good_tracked, got ", min_tracked, " and ", good_tracked);
  if (!(min_landmark_depth_m > 0 && max_landmark_depth_m > min_landmark_depth_m + 0.3))
    return fail("landmark depths must satisfy 0 < min_landmark_depth_m < max_landmark_depth_m - 0.3, got ",
                min_landmark_depth_m, " and ", max_landmark_depth_m);
  if (!(min_projection_depth_m > 0))
    return fail("min_projection_depth_m must be > 0, got ", min_projection_depth_m);
  if (ransac_iterations < 1) return fail("ransac_iterations must be >= 1, got ", ransac_iterations);
  if (!(ransac_confidence > 0 && ransac_confidence < 1))
    return fail("ransac_confidence must be in (0, 1), got ", ransac_confidence);
  if (!(reprojection_sigma_px > 0))
    return fail("reprojection_sigma_px must be > 0, got ", reprojection_sigma_px);
  if (!(gyro_bias_prior_sigma > 0 && accel_bias_prior_sigma > 0))
    return fail("bias prior sigmas must be > 0, got ", gyro_bias_prior_sigma, " and ",
                accel_bias_prior_sigma);
  if (!(initial_gyro_bias_sigma > 0 && initial_accel_bias_sigma > 0))
    return fail("initial bias sigmas must be > 0, got ", initial_gyro_bias_sigma, " and ",
                initial_accel_bias_sigma);
  if (max_iterations < 1) return fail("max_iterations must be >= 1, got ", max_iterations);
  if (!(max_optimisation_time_s >= 0))
    return fail("max_optimisation_time_s must be >= 0 (0: no time limit), got ", max_optimisation_time_s);
  if (!(max_imu_factor_s > 0)) return fail("max_imu_factor_s must be > 0, got ", max_imu_factor_s);
  if (!(max_prediction_disagreement_m > 0 && max_prediction_disagreement_rad > 0))
    return fail("max_prediction_disagreement_m and _rad must be > 0, got ", max_prediction_disagreement_m,
                " and ", max_prediction_disagreement_rad);
  return true;
}

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

constexpr std::int64_t kImuGapNs = 50'000'000;  // 4× EuRoC's period, 10× the simulator's

VioState to_state(const WindowState& s) {
  VioState v;
  v.id = s.id;
  v.stamp_ns = s.stamp_ns;
  v.T_WS = s.T_WS();
  v.velocity_W = s.velocity();
  v.gyro_bias = s.gyro_bias();
  v.accel_bias = s.accel_bias();
  v.keyframe = s.keyframe;
  return v;
}

}  // namespace

// One frame's way through add_frame, step by step (the header's paragraph).
struct Prediction {  // the IMU's guess of the new state, before the images
  WindowState state;
  std::optional<ImuPreintegration> from_previous;
  Eigen::Isometry3d T_WS = Eigen::Isometry3d::Identity();
  std::optional<BiasPrior> initial_bias_prior;  // the first state's
};
using LandmarkMatch = std::pair<std::uint64_t, int>;  // landmark id, keypoint index
struct Tracking {  // the matches kept and the pose the optimisation starts from
  std::vector<LandmarkMatch> inliers;
  Eigen::Isometry3d T_WS_initial = Eigen::Isometry3d::Identity();
};

struct VisualInertialOdometry::Impl {
  Impl(const VioOptions& o, VioCounters& c) : options(o), counters(c), frontend(o.frontend, o.camera) {
    window_options.camera = o.camera;
    window_options.T_SC = o.T_SC;
    window_options.gravity_W = Eigen::Vector3d(0, 0, -o.gravity_mps2);
    window_options.reprojection_sigma_px = o.reprojection_sigma_px;
    window_options.max_iterations = o.max_iterations;
    window_options.max_time_s = o.max_optimisation_time_s;
  }

  const VioOptions& options;
  VioCounters& counters;
  StereoFrontend frontend;
  WindowOptimisationOptions window_options;
  Window window;
  std::deque<ImuMeasurement> imu;
  std::uint64_t next_state_id = 1, next_landmark_id = 1;
  bool initialised = false, lost = false;
  std::int64_t last_frame_ns = std::numeric_limits<std::int64_t>::min();
  std::int64_t oldest_stamp_ns = 0;  // of the window: IMU samples from here on are kept
  std::optional<VioState> propagation;

  ImuPreintegration preintegrate(std::int64_t t0, std::int64_t t1, const Eigen::Vector3d& bg,
                                 const Eigen::Vector3d& ba, const ImuNoiseParameters& noise) const {
    ImuPreintegration pre(bg, ba, noise);
    if (imu.empty() || t1 <= t0) return pre;
    // The sample in force at t0: the last one at or before it (or the first one).
    std::size_t i = 0;
    while (i + 1 < imu.size() && imu[i + 1].stamp_ns <= t0) ++i;
    std::int64_t now = t0;
    while (now < t1) {
      const bool has_next = i + 1 < imu.size();
      const std::int64_t end = has_next ? std::min(t1, imu[i + 1].stamp_ns) : t1;
      if (end > now) {
        // Between two samples their mean; past the newest, the newest held.
        const Eigen::Vector3d w = has_next ? 0.5 * (imu[i].angular_velocity + imu[i + 1].angular_velocity)
                                           : imu[i].angular_velocity;
        const Eigen::Vector3d a = has_next
                                      ? 0.5 * (imu[i].linear_acceleration + imu[i + 1].linear_acceleration)
                                      : imu[i].linear_acceleration;
        pre.integrate(w, a, static_cast<double>(end - now) * 1e-9);
      }
      now = end;
      if (has_next) ++i;
    }
    return pre;
  }

  // Moves the odometry state on to time t (a sample's stamp) with the IMU, if it is behind.
  void propagate_to(std::int64_t t, const ImuNoiseParameters& noise) {
    if (!propagation || t <= propagation->stamp_ns) return;
    VioState& p = *propagation;
    const ImuPreintegration step = preintegrate(p.stamp_ns, t, p.gyro_bias, p.accel_bias, noise);
    const NavState end = predict({p.T_WS.linear(), p.T_WS.translation(), p.velocity_W}, step,
                                 window_options.gravity_W, p.gyro_bias, p.accel_bias);
    p.T_WS.linear() = end.R_WS;
    p.T_WS.translation() = end.p_WS;
    p.velocity_W = end.v_W;
    p.stamp_ns = t;
  }

  // The new state as the IMU predicts it from the newest one (the first from the static
  // initialisation); none while the IMU cannot initialise yet.
  std::optional<Prediction> predict_state(std::int64_t stamp_ns) const {
    Prediction p;
    p.state.id = next_state_id;
    p.state.stamp_ns = stamp_ns;
    if (!initialised) {
      const std::vector<ImuMeasurement> samples(imu.begin(), imu.end());
      const InitialState init = initialise_from_imu(samples, stamp_ns, options.initialisation);
      if (!init.ok) return std::nullopt;
      counters.moving_initialisation = !init.static_start;
      p.T_WS.linear() = init.R_WS;
      p.T_WS.translation() = options.initial_position;
      p.state.speed_bias[3] = init.gyro_bias.x();
      p.state.speed_bias[4] = init.gyro_bias.y();
      p.state.speed_bias[5] = init.gyro_bias.z();
      // Unheld, the first seconds' few keyframes trade the attitude against the
      // accelerometer bias (0.1–0.3 m/s² on forest take-offs), which the pass-on priors
      // then keep: a body-fixed tilt that makes the vehicle climb while its estimate holds
      // its height.
      BiasPrior& prior = p.initial_bias_prior.emplace();
      prior.state_id = p.state.id;
      prior.mean.head<3>() = init.gyro_bias;
      if (init.static_start) {
        prior.sigma.head<3>() = init.gyro_bias_standard_error.cwiseMax(options.gyro_bias_prior_sigma);
      } else {
        prior.sigma.head<3>().setConstant(options.initial_gyro_bias_sigma);
      }
      prior.sigma.tail<3>().setConstant(options.initial_accel_bias_sigma);
      return p;
    }
    const WindowState& previous = window.states.rbegin()->second;
    p.from_previous =
        preintegrate(previous.stamp_ns, stamp_ns, previous.gyro_bias(), previous.accel_bias(), options.imu);
    const Eigen::Isometry3d T = previous.T_WS();
    const NavState predicted = predict({T.linear(), T.translation(), previous.velocity()}, *p.from_previous,
                                       window_options.gravity_W, previous.gyro_bias(), previous.accel_bias());
    p.T_WS.linear() = predicted.R_WS;
    p.T_WS.translation() = predicted.p_WS;
    std::copy(previous.speed_bias, previous.speed_bias + 9, p.state.speed_bias);
    p.state.velocity() = predicted.v_W;
    return p;
  }

  // The window's landmarks in front of the predicted camera, matched around their
  // predicted projections (wider after a lost frame).
  std::vector<LandmarkMatch> match_landmarks(const Eigen::Isometry3d& T_CW_predicted,
                                             const std::vector<Keypoint>& keypoints) const {
    const StereoCamera& camera = options.camera;
    std::vector<ProjectedLandmark> projected;
    std::vector<std::uint64_t> projected_ids;
    for (const auto& [id, l] : window.landmarks) {
      const Eigen::Vector3d p_C = T_CW_predicted * l.position();
      if (p_C.z() < options.min_projection_depth_m) continue;
      const Eigen::Vector2d uv = camera.project(p_C);
      if (!camera.in_image(uv)) continue;
      projected.push_back({uv, l.descriptor});
      projected_ids.push_back(id);
    }
    const auto match =
        match_projections(projected, keypoints, lost ? options.lost_match_radius_px : options.match_radius_px,
                          options.max_hamming, options.match_ratio);
    std::vector<LandmarkMatch> pairs;
    for (std::size_t i = 0; i < match.size(); ++i) {
      if (match[i] >= 0) pairs.emplace_back(projected_ids[i], match[i]);
    }
    return pairs;
  }

  // RANSAC on the 3D–2D matches arbitrated by the IMU: a consensus far from the
  // prediction is a wrong one (repeated bark texture), and the matches the prediction
  // itself explains are kept instead. A well-supported consensus seeds the optimisation.
  Tracking arbitrate_matches(const std::vector<LandmarkMatch>& pairs, const std::vector<Keypoint>& keypoints,
                             const Eigen::Isometry3d& T_WS_predicted,
                             const Eigen::Isometry3d& T_CW_predicted) const {
    Tracking t;
    t.T_WS_initial = T_WS_predicted;
    if (pairs.size() < 6) return t;
    const StereoCamera& camera = options.camera;
    std::vector<cv::Point3d> object;
    std::vector<cv::Point2d> image;
    for (const auto& [lid, k] : pairs) {
      const Eigen::Vector3d p = window.landmarks.at(lid).position();
      object.emplace_back(p.x(), p.y(), p.z());
      image.emplace_back(keypoints[k].uv.x(), keypoints[k].uv.y());
    }
    const cv::Matx33d K(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
    const Eigen::AngleAxisd aa(T_CW_predicted.linear());
    const Eigen::Vector3d r = aa.angle() * aa.axis(), tr = T_CW_predicted.translation();
    cv::Mat rvec = (cv::Mat_<double>(3, 1) << r.x(), r.y(), r.z());
    cv::Mat tvec = (cv::Mat_<double>(3, 1) << tr.x(), tr.y(), tr.z());
    std::vector<int> inlier_indices;
    cv::theRNG().state = 0x5eed0000 + counters.frames;  // RANSAC's samples: repeatable runs
    const bool ok =
        cv::solvePnPRansac(object, image, K, cv::noArray(), rvec, tvec, true, options.ransac_iterations,
                           static_cast<float>(options.ransac_threshold_px), options.ransac_confidence,
                           inlier_indices, cv::SOLVEPNP_ITERATIVE);
    if (ok) {
      for (const int i : inlier_indices) t.inliers.push_back(pairs[static_cast<std::size_t>(i)]);
      const Eigen::Vector3d rv(rvec.at<double>(0), rvec.at<double>(1), rvec.at<double>(2));
      Eigen::Isometry3d T_CW = Eigen::Isometry3d::Identity();
      T_CW.linear() = exp_so3(rv);
      T_CW.translation() = Eigen::Vector3d(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
      const Eigen::Isometry3d T_WS_pnp = T_CW.inverse() * options.T_SC.inverse();
      const Eigen::Isometry3d disagreement = T_WS_predicted.inverse() * T_WS_pnp;
      if (disagreement.translation().norm() > options.max_prediction_disagreement_m ||
          Eigen::AngleAxisd(disagreement.linear()).angle() > options.max_prediction_disagreement_rad) {
        ++counters.rejected_consensus;
        t.inliers.clear();
      } else if (static_cast<int>(t.inliers.size()) >= options.min_tracked) {
        t.T_WS_initial = T_WS_pnp;
      }
    }
    if (t.inliers.empty()) {
      for (const auto& [lid, k] : pairs) {
        const Eigen::Vector3d p_C = T_CW_predicted * window.landmarks.at(lid).position();
        if (p_C.z() > options.min_projection_depth_m &&
            (camera.project(p_C) - keypoints[k].uv).norm() < options.ransac_threshold_px) {
          t.inliers.emplace_back(lid, k);
        }
      }
    }
    return t;
  }

  // Keyframe by overlap: the share of the image's occupied cells still covered by
  // matches. A frame without features (sky) would only push good keyframes out.
  bool needs_keyframe(const std::vector<Keypoint>& keypoints, const std::vector<LandmarkMatch>& inliers,
                      int stereo_matches, bool tracking) const {
    const FrontendOptions& f = options.frontend;
    const StereoCamera& camera = options.camera;
    auto cell = [&](const Eigen::Vector2d& uv) {
      const int col = std::clamp(static_cast<int>(uv.x() * f.grid_cols / camera.width), 0, f.grid_cols - 1);
      const int row = std::clamp(static_cast<int>(uv.y() * f.grid_rows / camera.height), 0, f.grid_rows - 1);
      return row * f.grid_cols + col;
    };
    std::set<int> detected_cells, matched_cells;
    for (const auto& k : keypoints) detected_cells.insert(cell(k.uv));
    for (const auto& [lid, k] : inliers) matched_cells.insert(cell(keypoints[k].uv));
    const double overlap = detected_cells.empty() ? 1.0
                                                  : static_cast<double>(matched_cells.size()) /
                                                        static_cast<double>(detected_cells.size());
    const bool featureless = stereo_matches < options.min_tracked;
    return !featureless && (overlap < options.keyframe_overlap || !tracking);
  }

  // The new state joins the window with its matched observations.
  WindowState& add_state(Prediction prediction, const Tracking& tracking,
                         const std::vector<Keypoint>& keypoints) {
    prediction.state.set_T_WS(tracking.T_WS_initial);
    prediction.state.from_previous = std::move(prediction.from_previous);
    if (prediction.initial_bias_prior) window.bias_prior = prediction.initial_bias_prior;
    WindowState& added =
        window.states.emplace(prediction.state.id, std::move(prediction.state)).first->second;
    ++next_state_id;
    // A landmark keeps the descriptor it was triangulated with. Taking each new match's
    // instead let tracks walk along bark streaks, one similar keypoint at a time, toward
    // wherever the prediction pointed: a height drift that confirmed itself.
    for (const auto& [lid, k] : tracking.inliers) {
      window.landmarks.at(lid).observations.push_back({added.id, keypoints[k].uv, keypoints[k].right_u});
    }
    return added;
  }

  // The bounded optimisation; observations the optimum does not explain are outliers.
  void optimise() {
    optimise_window(window, window_options);
    for (auto& entry : window.landmarks) {
      Landmark& l = entry.second;
      std::erase_if(l.observations, [&](const Observation& o) {
        return reprojection_error_px(window, l, o, window_options) > options.outlier_threshold_px;
      });
    }
  }

  // New landmarks from the keyframe's stereo matches that no landmark explains yet.
  void triangulate_landmarks(const WindowState& keyframe, const std::vector<Keypoint>& keypoints,
                             const std::vector<LandmarkMatch>& inliers) {
    std::vector<bool> used(keypoints.size(), false);
    for (const auto& [lid, k] : inliers) used[static_cast<std::size_t>(k)] = true;
    const Eigen::Isometry3d T_WC = keyframe.T_WS() * options.T_SC;
    for (std::size_t k = 0; k < keypoints.size(); ++k) {
      if (used[k] || !keypoints[k].has_stereo()) continue;
      const Eigen::Vector3d p_C = triangulate(options.camera, keypoints[k].uv, keypoints[k].right_u);
      if (p_C.z() < options.min_landmark_depth_m || p_C.z() > options.max_landmark_depth_m) continue;
      Landmark l;
      l.id = next_landmark_id++;
      const Eigen::Vector3d p_W = T_WC * p_C;
      std::copy(p_W.data(), p_W.data() + 3, l.p_W);
      l.descriptor = keypoints[k].descriptor;
      l.observations.push_back({keyframe.id, keypoints[k].uv, keypoints[k].right_u});
      window.landmarks.emplace(l.id, std::move(l));
    }
  }

  // The keyframe leaving becomes a pose-graph frame: its IMU factor to its successor stays,
  // and where it shares enough landmarks with a keyframe of the window, an edge to the one
  // it shares most with (whose observations stay in the window too, so they enter the edge
  // at half weight). Returns whether it was kept.
  bool keep_in_pose_graph(const WindowState& leaving) {
    if (options.pose_graph_frames == 0) return false;
    std::map<std::uint64_t, std::vector<slam::CoObservation>> shared;  // by keyframe
    for (const auto& [lid, l] : window.landmarks) {
      const auto a = std::find_if(l.observations.begin(), l.observations.end(),
                                  [&](const Observation& o) { return o.state_id == leaving.id; });
      if (a == l.observations.end()) continue;
      for (const Observation& b : l.observations) {
        const auto other = window.states.find(b.state_id);  // a frame that just left has none
        if (b.state_id == leaving.id || other == window.states.end() || !other->second.keyframe) continue;
        shared[b.state_id].push_back({l.position(), a->uv, b.uv, a->right_u, b.right_u, 0.5});
      }
    }
    slam::RelativePoseEdgeOptions edge_options;
    edge_options.sigma_px = options.reprojection_sigma_px;
    edge_options.min_landmarks = options.pose_graph_min_landmarks;
    const auto most = std::max_element(shared.begin(), shared.end(), [](const auto& x, const auto& y) {
      return x.second.size() < y.second.size();
    });
    const std::optional<slam::RelativePoseEdge> edge =
        most == shared.end()
            ? std::nullopt
            : slam::marginalised_relative_pose(leaving.T_WS(), window.states.at(most->first).T_WS(),
                                               most->second, options.camera, options.T_SC, edge_options);
    const auto successor = std::next(window.states.find(leaving.id));
    const bool imu_tied = successor != window.states.end() && successor->second.from_previous;
    if (!edge && !imu_tied) {  // nothing ties the past to the window any more
      window.pose_graph.clear();
      window.edges.clear();
      return false;
    }
    window.pose_graph.emplace(leaving.id, leaving);
    if (most != shared.end())
      window.edges.push_back(
          {leaving.id, most->first, static_cast<std::uint32_t>(most->second.size()), edge});
    while (static_cast<int>(window.pose_graph.size()) > options.pose_graph_frames) {
      const auto dropped = window.pose_graph.begin();
      std::erase_if(window.edges, [&](const PoseGraphEdge& e) {
        return e.from == dropped->first || e.to == dropped->first;
      });
      pass_biases_on(dropped->second, std::next(dropped)->second);
      window.pose_graph.erase(dropped);
    }
    return true;
  }

  // The oldest state leaving: its successor's IMU factor goes with it, what it knew of
  // the biases stays as a prior on the successor.
  void pass_biases_on(const WindowState& leaving, WindowState& successor) {
    successor.from_previous.reset();
    BiasPrior& prior = window.bias_prior.emplace();
    prior.state_id = successor.id;
    prior.mean << leaving.gyro_bias(), leaving.accel_bias();
    prior.sigma << Eigen::Vector3d::Constant(options.gyro_bias_prior_sigma),
        Eigen::Vector3d::Constant(options.accel_bias_prior_sigma);
  }

  // Slide: the window keeps the last T frames and the last M keyframes. A frame leaving
  // it merges its IMU factor into its successor's, so IMU errors link the whole window;
  // the oldest state leaving passes its biases on as a prior.
  void slide_window() {
    std::set<std::uint64_t> removed;
    auto remove_state = [&](std::map<std::uint64_t, WindowState>::iterator it, bool kept_in_pose_graph) {
      auto next = std::next(it);
      if (next != window.states.end()) {
        if (it == window.states.begin()) {
          if (!kept_in_pose_graph) pass_biases_on(it->second, next->second);
        } else {
          const WindowState& before = std::prev(it)->second;
          if (static_cast<double>(next->second.stamp_ns - before.stamp_ns) <=
              options.max_imu_factor_s * 1e9) {
            next->second.from_previous = preintegrate(before.stamp_ns, next->second.stamp_ns,
                                                      before.gyro_bias(), before.accel_bias(), options.imu);
          } else {
            next->second.from_previous.reset();  // hovering without keyframes: too long to linearise
          }
        }
      }
      removed.insert(it->first);
      window.states.erase(it);
    };
    if (static_cast<int>(window.states.size()) > options.imu_frames) {
      auto leaving = std::prev(window.states.end(), options.imu_frames + 1);
      if (!leaving->second.keyframe) remove_state(leaving, false);
    }
    int keyframes = 0;
    for (const auto& [id, s] : window.states) keyframes += s.keyframe;
    while (keyframes > options.keyframes) {
      auto oldest = std::find_if(window.states.begin(), window.states.end(),
                                 [](const auto& entry) { return entry.second.keyframe; });
      remove_state(oldest, keep_in_pose_graph(oldest->second));
      --keyframes;
    }
    for (auto it = window.landmarks.begin(); it != window.landmarks.end();) {
      std::erase_if(it->second.observations,
                    [&](const Observation& o) { return removed.count(o.state_id) > 0; });
      it = it->second.observations.empty() ? window.landmarks.erase(it) : std::next(it);
    }
    oldest_stamp_ns = window.states.begin()->second.stamp_ns;
  }

  // Every state in the window and its pose graph changed; covisibility among its
  // keyframes and along the pose graph's edges.
  void publish_window(VioUpdate& update) const {
    for (const auto& [id, s] : window.pose_graph) update.changed.push_back(to_state(s));
    for (const auto& [id, s] : window.states) update.changed.push_back(to_state(s));
    update.latest = to_state(window.states.rbegin()->second);
    std::map<std::pair<std::uint64_t, std::uint64_t>, std::uint32_t> shared;
    for (const auto& [lid, l] : window.landmarks) {
      std::set<std::uint64_t> seen_by;
      for (const auto& o : l.observations) {
        if (window.states.at(o.state_id).keyframe) seen_by.insert(o.state_id);
      }
      for (auto a = seen_by.begin(); a != seen_by.end(); ++a) {
        for (auto b = std::next(a); b != seen_by.end(); ++b) ++shared[{*a, *b}];
      }
    }
    for (const auto& [ids, n] : shared) update.covisibility.push_back({ids.first, ids.second, n});
    for (const PoseGraphEdge& e : window.edges) {
      update.covisibility.push_back({e.from, e.to, e.shared_landmarks});
    }
    update.landmarks = static_cast<int>(window.landmarks.size());
  }
};

VisualInertialOdometry::VisualInertialOdometry(const VioOptions& options)
    : options_(options), impl_(std::make_unique<Impl>(options_, counters_)) {}

VisualInertialOdometry::~VisualInertialOdometry() = default;

bool VisualInertialOdometry::add_imu(const ImuMeasurement& sample) {
  if (!sample.angular_velocity.allFinite() || !sample.linear_acceleration.allFinite()) {
    ++counters_.imu_non_finite;
    return false;
  }
  if (!impl_->imu.empty() && sample.stamp_ns <= impl_->imu.back().stamp_ns) {
    ++counters_.imu_out_of_order;
    return false;
  }
  if (!impl_->imu.empty() && sample.stamp_ns - impl_->imu.back().stamp_ns > kImuGapNs) ++counters_.imu_gaps;
  ++counters_.imu_samples;
  impl_->imu.push_back(sample);
  // Keep what the next frame's preintegration and a late initialisation need.
  const std::int64_t keep_from =
      impl_->initialised
          ? impl_->oldest_stamp_ns
          : sample.stamp_ns - static_cast<std::int64_t>((options_.initialisation.window_s + 1.0) * 1e9);
  while (impl_->imu.size() > 2 && impl_->imu[1].stamp_ns <= keep_from) impl_->imu.pop_front();

  impl_->propagate_to(sample.stamp_ns, options_.imu);
  return true;
}

bool VisualInertialOdometry::imu_covers(std::int64_t stamp_ns) const {
  return !impl_->imu.empty() && impl_->imu.back().stamp_ns >= stamp_ns;
}

std::optional<VioState> VisualInertialOdometry::propagated() const { return impl_->propagation; }

void VisualInertialOdometry::move_window(const Eigen::Isometry3d& T_WnewW) {
  Window& w = impl_->window;
  const Eigen::Matrix3d R = T_WnewW.linear();
  for (auto* states : {&w.states, &w.pose_graph}) {
    for (auto& [id, state] : *states) {
      state.set_T_WS(T_WnewW * state.T_WS());
      state.velocity() = R * state.velocity();
    }
  }
  for (auto& [id, landmark] : w.landmarks) {
    const Eigen::Vector3d p = T_WnewW * landmark.position();
    std::copy(p.data(), p.data() + 3, landmark.p_W);
  }
  if (w.gauge) w.gauge->second = T_WnewW * w.gauge->second;
  if (auto& p = impl_->propagation) {
    p->T_WS = T_WnewW * p->T_WS;
    p->velocity_W = R * p->velocity_W;
  }
}

std::optional<VioUpdate> VisualInertialOdometry::add_frame(std::int64_t stamp_ns, const GrayImage& left,
                                                           const GrayImage& right) {
  const auto start = Clock::now();
  Impl& m = *impl_;
  if (stamp_ns <= m.last_frame_ns) {
    ++counters_.frames_out_of_order;
    return std::nullopt;
  }
  if (m.imu.empty() || m.imu.back().stamp_ns < stamp_ns - kImuGapNs) ++counters_.frames_without_imu;
  std::optional<Prediction> prediction = m.predict_state(stamp_ns);
  if (!prediction) {
    ++counters_.frames_before_initialisation;
    return std::nullopt;
  }
  m.last_frame_ns = stamp_ns;
  ++counters_.frames;

  VioUpdate update;
  const auto detect_start = Clock::now();
  std::vector<Keypoint> all_keypoints = m.frontend.detect_keypoints(left);
  const std::vector<Keypoint> right_keypoints = m.frontend.detect_keypoints(right);
  update.timings.detect_ms = ms_since(detect_start);

  const auto match_start = Clock::now();
  m.frontend.match_stereo(all_keypoints, right_keypoints);
  m.frontend.refine_stereo(left, right, all_keypoints);
  // Corners are tracked and triangulated; place recognition gets every keypoint.
  std::vector<Keypoint> keypoints;
  std::copy_if(all_keypoints.begin(), all_keypoints.end(), std::back_inserter(keypoints),
               [](const Keypoint& k) { return k.corner; });
  update.stereo_matches = static_cast<int>(
      std::count_if(keypoints.begin(), keypoints.end(), [](const Keypoint& k) { return k.has_stereo(); }));
  const Eigen::Isometry3d T_CW_predicted = (prediction->T_WS * options_.T_SC).inverse();
  const std::vector<LandmarkMatch> pairs = m.match_landmarks(T_CW_predicted, keypoints);
  const Tracking tracked = m.arbitrate_matches(pairs, keypoints, prediction->T_WS, T_CW_predicted);
  update.timings.match_ms = ms_since(match_start);
  update.tracked = static_cast<int>(tracked.inliers.size());
  update.keypoints = static_cast<int>(keypoints.size());

  const bool first = !m.initialised;
  const bool tracking = first || update.tracked >= options_.min_tracked;
  if (!tracking) ++counters_.lost_frames;
  if (tracking && m.lost) ++counters_.recoveries;
  prediction->state.keyframe =
      first || m.needs_keyframe(keypoints, tracked.inliers, update.stereo_matches, tracking);
  const WindowState& added = m.add_state(std::move(*prediction), tracked, keypoints);

  const auto optimise_start = Clock::now();
  if (!first) m.optimise();
  update.timings.optimise_ms = ms_since(optimise_start);
  const bool new_keyframe = added.keyframe;
  if (new_keyframe) {
    ++counters_.keyframes;
    m.triangulate_landmarks(added, keypoints, tracked.inliers);
  }
  m.slide_window();

  m.publish_window(update);
  if (new_keyframe) update.keyframe_keypoints = std::move(all_keypoints);
  update.status = tracking ? TrackingStatus::kTracking : TrackingStatus::kLost;
  update.tracking_quality =
      first ? 1.0f
            : std::min(1.0f, static_cast<float>(update.tracked) / static_cast<float>(options_.good_tracked));
  m.initialised = true;
  m.lost = !tracking;

  // Odometry continues from the new estimate with the samples already past the frame.
  m.propagation = update.latest;
  for (const auto& s : m.imu) m.propagate_to(s.stamp_ns, options_.imu);
  update.timings.total_ms = ms_since(start);
  return update;
}

}  // namespace canopy::estimator::vio
