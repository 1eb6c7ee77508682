#include "vio_evaluation.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <optional>

#include "canopy/eval/trajectory.hpp"

namespace canopy::estimator::vio::test {

namespace {

void append_pose(eval::Trajectory& trajectory, double t, const Eigen::Isometry3d& T) {
  trajectory.stamps.push_back(t);
  trajectory.positions.push_back(T.translation());
  trajectory.orientations.emplace_back(T.linear());
}

}  // namespace

VioOptions options_for(const SimulatedSequence& sequence) {
  VioOptions o;
  o.camera = sequence.camera();
  o.T_SC = sequence.T_SC();
  o.imu = sequence.imu_noise();
  return o;
}

VioRun run_vio(const SimulatedSequence& sequence, const VioOptions& options, slam::SlamBackend* slam,
               const slam::PoseGraphOptions& pose_graph) {
  VisualInertialOdometry vio(options);
  std::optional<std::pair<slam::BackgroundSolve, slam::PoseGraphSolution>> solved;
  const auto& imu = sequence.imu();
  std::size_t next_imu = 0;
  VioRun run;
  eval::Trajectory truth, estimate;
  std::map<std::uint64_t, VioState> keyframes;  // as last estimated
  std::optional<Eigen::Isometry3d> first_truth, first_estimate;
  Eigen::Isometry3d last_truth = Eigen::Isometry3d::Identity(), last_estimate = Eigen::Isometry3d::Identity();
  double first_t = 0, last_t = 0;
  const int w = options.camera.width, h = options.camera.height;
  for (std::size_t f = 0; f < sequence.frame_stamps().size(); ++f) {
    const std::int64_t stamp = sequence.frame_stamps()[f];
    while (next_imu < imu.size() && imu[next_imu].stamp_ns <= stamp) vio.add_imu(imu[next_imu++]);
    const auto images = sequence.render(f);
    auto update = vio.add_frame(stamp, {w, h, w, images.left.data()}, {w, h, w, images.right.data()});
    if (!update) continue;
    if (slam != nullptr) {
      std::optional<slam::LoopClosingTimings> timings;
      const auto began = std::chrono::steady_clock::now();
      const auto closure = slam->process(vio, *update, &timings);
      run.slam_ms.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - began).count());
      if (timings) run.loop_timings.push_back(*timings);
      if (closure && closure->accepted()) {
        ++run.loops;
        run.closures.push_back(*closure);
      }
      // As estimator.vislam in lockstep: a graph solved after the frame it was taken at,
      // merged at the next.
      if (solved) {
        if (slam->merge(solved->first, solved->second, vio, *update).merged) ++run.merges;
        solved.reset();
      }
      if (auto solve = slam->take_pose_graph()) {
        slam::PoseGraphSolution solution = slam::optimise_pose_graph(solve->graph, pose_graph);
        solved.emplace(std::move(*solve), std::move(solution));
      }
    }
    for (const VioState& s : update->changed) {
      if (!s.keyframe) continue;
      keyframes[s.id] = s;
      run.keyframe_stamps_ns[s.id] = s.stamp_ns;
    }
    ++run.frames;
    run.lost += update->status == TrackingStatus::kLost;
    run.mean_detect_ms += update->timings.detect_ms;
    run.mean_match_ms += update->timings.match_ms;
    run.mean_optimise_ms += update->timings.optimise_ms;
    run.mean_total_ms += update->timings.total_ms;
    run.total_ms.push_back(update->timings.total_ms);
    const double t = static_cast<double>(stamp) * 1e-9;
    const Eigen::Isometry3d T_true = sequence.T_WS(t);
    append_pose(truth, t, T_true);
    append_pose(estimate, t, update->latest.T_WS);
    if (!first_truth) {
      first_truth = T_true;
      first_estimate = update->latest.T_WS;
      first_t = t;
    }
    last_truth = T_true;
    last_estimate = update->latest.T_WS;
    last_t = t;
    run.latest = update->latest;
  }
  run.counters = vio.counters();
  if (run.frames < 3) return run;
  for (double* m : {&run.mean_detect_ms, &run.mean_match_ms, &run.mean_optimise_ms, &run.mean_total_ms}) {
    *m /= run.frames;
  }
  run.distance_m = sequence.distance_m(first_t, last_t);
  run.ate_m = eval::absolute_position_error(truth, estimate, eval::Alignment::se3, 1e-3).rmse;
  eval::Trajectory keyframe_truth, keyframe_estimate;
  for (const auto& [id, s] : keyframes) {
    const double t = static_cast<double>(s.stamp_ns) * 1e-9;
    append_pose(keyframe_truth, t, sequence.T_WS(t));
    append_pose(keyframe_estimate, t, s.T_WS);
  }
  run.keyframe_ate_m =
      eval::absolute_position_error(keyframe_truth, keyframe_estimate, eval::Alignment::se3, 1e-3).rmse;
  const Eigen::Isometry3d aligned_end = *first_truth * first_estimate->inverse() * last_estimate;
  run.end_error_m = aligned_end.translation() - last_truth.translation();
  run.drift_pct = 100 * run.end_error_m.norm() / run.distance_m;
  return run;
}

EurocRun run_euroc(const std::string& mav0, const std::string& ground_truth_csv) {
  EurocRun run;
  run.sequence = dataset::read_euroc(mav0, ground_truth_csv);
  const rig::StereoRectifier rectifier(run.sequence.calibration);
  const auto& r = rectifier.rectified();
  const auto& imu = run.sequence.calibration.imu;
  VioOptions o;
  o.camera = {r.fx, r.fy, r.cx, r.cy, r.baseline_m, r.width, r.height};
  o.T_SC = r.T_SC1;
  o.imu = {imu.gyro_noise_density, imu.gyro_random_walk, imu.accel_noise_density, imu.accel_random_walk};
  VisualInertialOdometry vio(o);
  std::size_t next = 0;
  const int w = r.width, h = r.height;
  std::vector<std::uint8_t> left(static_cast<std::size_t>(w) * h), right(left.size());
  for (const auto& frame : run.sequence.frames) {
    while (next < run.sequence.imu.size() && run.sequence.imu[next].stamp_ns <= frame.stamp_ns) {
      const auto& s = run.sequence.imu[next++];
      vio.add_imu({s.stamp_ns, s.angular_velocity, s.linear_acceleration});
    }
    const auto raw_left = dataset::load_mono8(frame.left_path, w, h);
    const auto raw_right = dataset::load_mono8(frame.right_path, w, h);
    rectifier.rectify(raw_left.data(), raw_right.data(), left.data(), right.data());
    if (auto u = vio.add_frame(frame.stamp_ns, {w, h, w, left.data()}, {w, h, w, right.data()})) {
      run.updates.push_back(*u);
      run.stamps.push_back(frame.stamp_ns);
    }
  }
  run.counters = vio.counters();
  return run;
}

const dataset::EurocGroundTruth& nearest_ground_truth(
    const std::vector<dataset::EurocGroundTruth>& ground_truth, std::int64_t stamp_ns) {
  return *std::min_element(ground_truth.begin(), ground_truth.end(), [&](const auto& a, const auto& b) {
    return std::abs(a.stamp_ns - stamp_ns) < std::abs(b.stamp_ns - stamp_ns);
  });
}

}  // namespace canopy::estimator::vio::test
