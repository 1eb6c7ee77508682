#include "canopy/estimator/vio/visual_inertial_odometry.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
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
  if (!(keyframe_overlap > 0 && keyframe_overlap < 1))
    return fail("keyframe_overlap must be in (0, 1), got ", keyframe_overlap);
  if (!(match_radius_px > 0 && lost_match_radius_px >= match_radius_px))
    return fail("match radii must satisfy 0 < match_radius_px <= lost_match_radius_px, got ", match_radius_px,
                " and ", lost_match_radius_px);
  if (max_hamming < 1 || max_hamming > 256) return fail("max_hamming must be in [1, 256], got ", max_hamming);
  if (!(ransac_threshold_px > 0)) return fail("ransac_threshold_px must be > 0, got ", ransac_threshold_px);
  if (!(outlier_threshold_px > 0))
    return fail("outlier_threshold_px must be > 0, got ", outlier_threshold_px);
  if (min_tracked < 6 || good_tracked < min_tracked)
    return fail("need 6 <= min_tracked <= good_tracked, got ", min_tracked, " and ", good_tracked);
  if (!(max_landmark_depth_m > 0.5))
    return fail("max_landmark_depth_m must be > 0.5, got ", max_landmark_depth_m);
  if (!(reprojection_sigma_px > 0))
    return fail("reprojection_sigma_px must be > 0, got ", reprojection_sigma_px);
  if (!(gyro_bias_prior_sigma > 0 && accel_bias_prior_sigma > 0))
    return fail("bias prior sigmas must be > 0, got ", gyro_bias_prior_sigma, " and ",
                accel_bias_prior_sigma);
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

struct VisualInertialOdometry::Impl {
  explicit Impl(const VioOptions& o) : frontend(o.frontend, o.camera) {
    window_options.camera = o.camera;
    window_options.T_SC = o.T_SC;
    window_options.gravity_W = Eigen::Vector3d(0, 0, -o.gravity_mps2);
    window_options.reprojection_sigma_px = o.reprojection_sigma_px;
    window_options.gyro_bias_prior_sigma = o.gyro_bias_prior_sigma;
    window_options.accel_bias_prior_sigma = o.accel_bias_prior_sigma;
    window_options.max_iterations = o.max_iterations;
    window_options.max_time_s = o.max_optimisation_time_s;
  }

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
        pre.integrate(w, a, (end - now) * 1e-9);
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
};

VisualInertialOdometry::VisualInertialOdometry(const VioOptions& options)
    : options_(options), impl_(std::make_unique<Impl>(options)) {}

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

std::optional<VioUpdate> VisualInertialOdometry::add_frame(std::int64_t stamp_ns, const GrayImage& left,
                                                           const GrayImage& right) {
  const auto start = Clock::now();
  Impl& m = *impl_;
  if (stamp_ns <= m.last_frame_ns) {
    ++counters_.frames_out_of_order;
    return std::nullopt;
  }
  if (m.imu.empty() || m.imu.back().stamp_ns < stamp_ns - kImuGapNs) ++counters_.frames_without_imu;

  WindowState state;
  state.id = m.next_state_id;
  state.stamp_ns = stamp_ns;
  std::optional<ImuPreintegration> pre;
  Eigen::Isometry3d T_WS_predicted = Eigen::Isometry3d::Identity();
  if (!m.initialised) {
    const std::vector<ImuMeasurement> samples(m.imu.begin(), m.imu.end());
    const InitialState init = initialise_from_imu(samples, stamp_ns, options_.initialisation);
    if (!init.ok) {
      ++counters_.frames_before_initialisation;
      return std::nullopt;
    }
    counters_.moving_initialisation = !init.static_start;
    T_WS_predicted.linear() = init.R_WS;
    T_WS_predicted.translation() = options_.initial_position;
    state.speed_bias[3] = init.gyro_bias.x();
    state.speed_bias[4] = init.gyro_bias.y();
    state.speed_bias[5] = init.gyro_bias.z();
  } else {
    const WindowState& previous = m.window.states.rbegin()->second;
    pre = m.preintegrate(previous.stamp_ns, stamp_ns, previous.gyro_bias(), previous.accel_bias(),
                         options_.imu);
    const Eigen::Isometry3d T = previous.T_WS();
    const NavState predicted =
        predict({T.linear(), T.translation(), previous.velocity()}, *pre, m.window_options.gravity_W,
                previous.gyro_bias(), previous.accel_bias());
    T_WS_predicted.linear() = predicted.R_WS;
    T_WS_predicted.translation() = predicted.p_WS;
    std::copy(previous.speed_bias, previous.speed_bias + 9, state.speed_bias);
    state.velocity() = predicted.v_W;
  }
  m.last_frame_ns = stamp_ns;
  ++counters_.frames;

  VioUpdate update;
  const auto detect_start = Clock::now();
  std::vector<Keypoint> keypoints = m.frontend.detect_keypoints(left);
  const std::vector<Keypoint> right_keypoints = m.frontend.detect_keypoints(right);
  update.timings.detect_ms = ms_since(detect_start);

  const auto match_start = Clock::now();
  m.frontend.match_stereo(keypoints, right_keypoints);
  m.frontend.refine_stereo(left, right, keypoints);
  update.stereo_matches = static_cast<int>(
      std::count_if(keypoints.begin(), keypoints.end(), [](const Keypoint& k) { return k.has_stereo(); }));

  // Temporal matching: the window's landmarks projected with the predicted pose.
  const StereoCamera& camera = options_.camera;
  const Eigen::Isometry3d T_CW_predicted = (T_WS_predicted * options_.T_SC).inverse();
  std::vector<ProjectedLandmark> projected;
  std::vector<std::uint64_t> projected_ids;
  for (const auto& [id, l] : m.window.landmarks) {
    const Eigen::Vector3d p_C = T_CW_predicted * l.position();
    if (p_C.z() < 0.1) continue;
    const Eigen::Vector2d uv = camera.project(p_C);
    if (!camera.in_image(uv)) continue;
    projected.push_back({uv, l.descriptor});
    projected_ids.push_back(id);
  }
  const auto match = match_projections(projected, keypoints,
                                       m.lost ? options_.lost_match_radius_px : options_.match_radius_px,
                                       options_.max_hamming, options_.frontend.ratio);
  std::vector<std::pair<std::uint64_t, int>> pairs;  // landmark id, keypoint index
  for (std::size_t i = 0; i < match.size(); ++i) {
    if (match[i] >= 0) pairs.emplace_back(projected_ids[i], match[i]);
  }

  // RANSAC on the 3D–2D matches; its pose also seeds the optimisation when well supported.
  Eigen::Isometry3d T_WS_initial = T_WS_predicted;
  std::vector<std::pair<std::uint64_t, int>> inliers;
  if (pairs.size() >= 6) {
    std::vector<cv::Point3d> object;
    std::vector<cv::Point2d> image;
    for (const auto& [lid, k] : pairs) {
      const Eigen::Vector3d p = m.window.landmarks.at(lid).position();
      object.emplace_back(p.x(), p.y(), p.z());
      image.emplace_back(keypoints[k].uv.x(), keypoints[k].uv.y());
    }
    const cv::Matx33d K(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
    const Eigen::AngleAxisd aa(T_CW_predicted.linear());
    const Eigen::Vector3d r = aa.angle() * aa.axis(), t = T_CW_predicted.translation();
    cv::Mat rvec = (cv::Mat_<double>(3, 1) << r.x(), r.y(), r.z());
    cv::Mat tvec = (cv::Mat_<double>(3, 1) << t.x(), t.y(), t.z());
    std::vector<int> inlier_indices;
    cv::theRNG().state = 0x5eed0000 + counters_.frames;  // RANSAC's samples: repeatable runs
    const bool ok = cv::solvePnPRansac(object, image, K, cv::noArray(), rvec, tvec, true, 100,
                                       static_cast<float>(options_.ransac_threshold_px), 0.99, inlier_indices,
                                       cv::SOLVEPNP_ITERATIVE);
    if (ok) {
      for (const int i : inlier_indices) inliers.push_back(pairs[static_cast<std::size_t>(i)]);
      const Eigen::Vector3d rv(rvec.at<double>(0), rvec.at<double>(1), rvec.at<double>(2));
      Eigen::Isometry3d T_CW = Eigen::Isometry3d::Identity();
      T_CW.linear() = exp_so3(rv);
      T_CW.translation() = Eigen::Vector3d(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
      const Eigen::Isometry3d T_WS_pnp = T_CW.inverse() * options_.T_SC.inverse();
      // Far from where the IMU says the frame is, the consensus is a wrong one (repeated
      // bark texture): the matches the prediction itself explains are kept instead.
      const Eigen::Isometry3d disagreement = T_WS_predicted.inverse() * T_WS_pnp;
      if (disagreement.translation().norm() > options_.max_prediction_disagreement_m ||
          Eigen::AngleAxisd(disagreement.linear()).angle() > options_.max_prediction_disagreement_rad) {
        ++counters_.rejected_consensus;
        inliers.clear();
      } else if (static_cast<int>(inliers.size()) >= options_.min_tracked) {
        T_WS_initial = T_WS_pnp;
      }
    }
    if (inliers.empty()) {
      for (const auto& [lid, k] : pairs) {
        const Eigen::Vector3d p_C = T_CW_predicted * m.window.landmarks.at(lid).position();
        if (p_C.z() > 0.1 && (camera.project(p_C) - keypoints[k].uv).norm() < options_.ransac_threshold_px) {
          inliers.emplace_back(lid, k);
        }
      }
    }
  }
  update.timings.match_ms = ms_since(match_start);
  update.tracked = static_cast<int>(inliers.size());
  update.keypoints = static_cast<int>(keypoints.size());

  const bool first = !m.initialised;
  const bool tracking = first || update.tracked >= options_.min_tracked;
  if (!tracking) ++counters_.lost_frames;
  if (tracking && m.lost) ++counters_.recoveries;

  // Keyframe by overlap: the share of the image's occupied cells still covered by matches.
  const FrontendOptions& f = options_.frontend;
  auto cell = [&](const Eigen::Vector2d& uv) {
    const int col = std::clamp(static_cast<int>(uv.x() * f.grid_cols / camera.width), 0, f.grid_cols - 1);
    const int row = std::clamp(static_cast<int>(uv.y() * f.grid_rows / camera.height), 0, f.grid_rows - 1);
    return row * f.grid_cols + col;
  };
  std::set<int> detected_cells, matched_cells;
  for (const auto& k : keypoints) detected_cells.insert(cell(k.uv));
  for (const auto& [lid, k] : inliers) matched_cells.insert(cell(keypoints[k].uv));
  const double overlap = detected_cells.empty() ? 1.0 : double(matched_cells.size()) / detected_cells.size();
  // A frame without features (sky) would only push good keyframes out of the window.
  const bool featureless = update.stereo_matches < options_.min_tracked;
  state.keyframe = first || (!featureless && (overlap < options_.keyframe_overlap || !tracking));

  state.set_T_WS(T_WS_initial);
  state.from_previous = pre;
  auto& added = m.window.states.emplace(state.id, state).first->second;
  ++m.next_state_id;
  for (const auto& [lid, k] : inliers) {
    Landmark& l = m.window.landmarks.at(lid);
    l.observations.push_back({added.id, keypoints[k].uv, keypoints[k].right_u});
    l.descriptor = keypoints[k].descriptor;
  }

  const auto optimise_start = Clock::now();
  if (!first) {
    optimise_window(m.window, m.window_options);
    // Observations the optimum does not explain are outliers.
    for (auto& [lid, l] : m.window.landmarks) {
      std::erase_if(l.observations, [&](const Observation& o) {
        return reprojection_error_px(m.window, l, o, m.window_options) > options_.outlier_threshold_px;
      });
    }
  }
  update.timings.optimise_ms = ms_since(optimise_start);

  if (added.keyframe) {
    ++counters_.keyframes;
    std::vector<bool> used(keypoints.size(), false);
    for (const auto& [lid, k] : inliers) used[static_cast<std::size_t>(k)] = true;
    const Eigen::Isometry3d T_WC = added.T_WS() * options_.T_SC;
    for (std::size_t k = 0; k < keypoints.size(); ++k) {
      if (used[k] || !keypoints[k].has_stereo()) continue;
      const Eigen::Vector3d p_C = triangulate(camera, keypoints[k].uv, keypoints[k].right_u);
      if (p_C.z() < 0.2 || p_C.z() > options_.max_landmark_depth_m) continue;
      Landmark l;
      l.id = m.next_landmark_id++;
      const Eigen::Vector3d p_W = T_WC * p_C;
      std::copy(p_W.data(), p_W.data() + 3, l.p_W);
      l.descriptor = keypoints[k].descriptor;
      l.observations.push_back({added.id, keypoints[k].uv, keypoints[k].right_u});
      m.window.landmarks.emplace(l.id, std::move(l));
    }
  }

  // Slide: the window keeps the last T frames and the last M keyframes. A frame leaving
  // it merges its IMU factor into its successor's, so IMU errors link the whole window.
  std::set<std::uint64_t> removed;
  auto remove_state = [&](std::map<std::uint64_t, WindowState>::iterator it) {
    auto next = std::next(it);
    if (next != m.window.states.end()) {
      if (it == m.window.states.begin()) {
        next->second.from_previous.reset();
        Eigen::Matrix<double, 6, 1> biases;
        biases << it->second.gyro_bias(), it->second.accel_bias();
        m.window.bias_prior = std::make_pair(next->first, biases);
      } else {
        const WindowState& before = std::prev(it)->second;
        if (next->second.stamp_ns - before.stamp_ns <= options_.max_imu_factor_s * 1e9) {
          next->second.from_previous = m.preintegrate(before.stamp_ns, next->second.stamp_ns,
                                                      before.gyro_bias(), before.accel_bias(), options_.imu);
        } else {
          next->second.from_previous.reset();  // hovering without keyframes: too long to linearise
        }
      }
    }
    removed.insert(it->first);
    m.window.states.erase(it);
  };
  if (static_cast<int>(m.window.states.size()) > options_.imu_frames) {
    auto leaving = std::prev(m.window.states.end(), options_.imu_frames + 1);
    if (!leaving->second.keyframe) remove_state(leaving);
  }
  int keyframes = 0;
  for (const auto& [id, s] : m.window.states) keyframes += s.keyframe;
  while (keyframes > options_.keyframes) {
    auto oldest = std::find_if(m.window.states.begin(), m.window.states.end(),
                               [](const auto& entry) { return entry.second.keyframe; });
    remove_state(oldest);
    --keyframes;
  }
  for (auto it = m.window.landmarks.begin(); it != m.window.landmarks.end();) {
    std::erase_if(it->second.observations,
                  [&](const Observation& o) { return removed.count(o.state_id) > 0; });
    it = it->second.observations.empty() ? m.window.landmarks.erase(it) : std::next(it);
  }
  m.oldest_stamp_ns = m.window.states.begin()->second.stamp_ns;

  // Output: every state in the window changed; covisibility among its keyframes.
  for (const auto& [id, s] : m.window.states) update.changed.push_back(to_state(s));
  update.latest = to_state(m.window.states.rbegin()->second);
  std::map<std::pair<std::uint64_t, std::uint64_t>, std::uint32_t> shared;
  for (const auto& [lid, l] : m.window.landmarks) {
    std::set<std::uint64_t> seen_by;
    for (const auto& o : l.observations) {
      if (m.window.states.at(o.state_id).keyframe) seen_by.insert(o.state_id);
    }
    for (auto a = seen_by.begin(); a != seen_by.end(); ++a) {
      for (auto b = std::next(a); b != seen_by.end(); ++b) ++shared[{*a, *b}];
    }
  }
  for (const auto& [ids, n] : shared) update.covisibility.push_back({ids.first, ids.second, n});
  update.landmarks = static_cast<int>(m.window.landmarks.size());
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
