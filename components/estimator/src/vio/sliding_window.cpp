#include "sliding_window.hpp"

#include <ceres/loss_function.h>
#include <ceres/manifold.h>
#include <ceres/problem.h>
#include <ceres/product_manifold.h>
#include <ceres/solver.h>

#include "cost_functions.hpp"

namespace canopy::estimator::vio {

Eigen::Isometry3d WindowState::T_WS() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(pose[0], pose[1], pose[2]);
  T.linear() = Eigen::Quaterniond(pose[6], pose[3], pose[4], pose[5]).normalized().toRotationMatrix();
  return T;
}

void WindowState::set_T_WS(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  pose[0] = T.translation().x();
  pose[1] = T.translation().y();
  pose[2] = T.translation().z();
  pose[3] = q.x();
  pose[4] = q.y();
  pose[5] = q.z();
  pose[6] = q.w();
}

WindowState* Window::find_pose(std::uint64_t id) {
  if (auto it = states.find(id); it != states.end()) return &it->second;
  if (auto it = pose_graph.find(id); it != pose_graph.end()) return &it->second;
  return nullptr;
}

namespace {

Eigen::Isometry3d right_camera(const WindowOptimisationOptions& o) {
  return o.T_SC * Eigen::Translation3d(o.camera.baseline_m, 0, 0);
}

// The bias prior: (b − b̄) / σ per component.
struct BiasPriorError {
  Eigen::Matrix<double, 6, 1> mean, inv_sigma;
  template <typename T>
  bool operator()(const T* speed_bias, T* residual) const {
    for (int k = 0; k < 6; ++k) residual[k] = (speed_bias[3 + k] - T(mean[k])) * T(inv_sigma[k]);
    return true;
  }
};

// Holds position and yaw of a pose at p̄, R̄ (tight), roll and pitch loosely: the error
// rotation in W is R R̄ᵀ; its z component is yaw.
struct GaugePrior {
  Eigen::Vector3d position;
  Eigen::Matrix3d rotation_transposed;
  double roll_pitch_weight;
  template <typename T>
  bool operator()(const T* pose, T* residual) const {
    constexpr double kTight = 1e4;  // 0.1 mm, 0.006°
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> p(pose);
    const Eigen::Map<const Eigen::Quaternion<T>> q(pose + 3);
    const Eigen::Matrix<T, 3, 3> error = q.normalized().toRotationMatrix() * rotation_transposed.cast<T>();
    const Eigen::Matrix<T, 3, 1> phi = log_so3_t<T>(error);
    for (int k = 0; k < 3; ++k) residual[k] = (p[k] - T(position[k])) * T(kTight);
    residual[3] = phi.x() * T(roll_pitch_weight);
    residual[4] = phi.y() * T(roll_pitch_weight);
    residual[5] = phi.z() * T(kTight);
    return true;
  }
};

}  // namespace

WindowOptimisationResult optimise_window(Window& window, const WindowOptimisationOptions& o) {
  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  ceres::ProductManifold<ceres::EuclideanManifold<3>, ceres::EigenQuaternionManifold> pose_manifold;
  ceres::CauchyLoss loss(o.robust_loss_px / o.reprojection_sigma_px);

  // Gauge: the oldest pose-graph frame, else the oldest keyframe; a new one takes its
  // current pose as the prior's mean.
  const WindowState* oldest = window.pose_graph.empty() ? nullptr : &window.pose_graph.begin()->second;
  for (auto it = window.states.begin(); !oldest && it != window.states.end(); ++it) {
    if (it->second.keyframe) oldest = &it->second;
  }
  if (!oldest && !window.states.empty()) oldest = &window.states.begin()->second;
  if (oldest && (!window.gauge || window.gauge->first != oldest->id)) {
    window.gauge = std::make_pair(oldest->id, oldest->T_WS());
  }

  for (auto& [id, s] : window.states) problem.AddParameterBlock(s.pose, 7, &pose_manifold);
  for (auto& [id, s] : window.pose_graph) problem.AddParameterBlock(s.pose, 7, &pose_manifold);
  if (window.gauge) {
    auto* prior = new GaugePrior{window.gauge->second.translation(),
                                 window.gauge->second.linear().transpose(), 1.0 / o.gauge_roll_pitch_sigma};
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<GaugePrior, 6, 7>(prior), nullptr,
                             window.find_pose(window.gauge->first)->pose);
  }
  for (const PoseGraphEdge& e : window.edges) {
    if (!e.relative_pose) continue;
    problem.AddResidualBlock(RelativePoseError::Create(*e.relative_pose), nullptr,
                             window.find_pose(e.from)->pose, window.find_pose(e.to)->pose);
  }
  const Eigen::Isometry3d T_SC2 = right_camera(o);
  const auto& c = o.camera;
  for (auto& [lid, l] : window.landmarks) {
    if (l.observations.size() < 2) continue;  // one view: nothing to constrain yet
    for (const auto& obs : l.observations) {
      auto& s = window.states.at(obs.state_id);
      problem.AddResidualBlock(
          ReprojectionError::Create(obs.uv, c.fx, c.fy, c.cx, c.cy, o.T_SC, o.reprojection_sigma_px), &loss,
          s.pose, l.p_W);
      if (obs.right_u >= 0) {
        problem.AddResidualBlock(ReprojectionError::Create(Eigen::Vector2d(obs.right_u, obs.uv.y()), c.fx,
                                                           c.fy, c.cx, c.cy, T_SC2, o.reprojection_sigma_px),
                                 &loss, s.pose, l.p_W);
      }
    }
  }
  // One IMU chain through the pose graph into the window: each frame's factor links it
  // to the state before it, whichever part that state is in.
  const WindowState* previous = nullptr;
  for (auto* part : {&window.pose_graph, &window.states}) {
    for (auto& [id, s] : *part) {
      problem.AddParameterBlock(s.speed_bias, 9);
      if (previous && s.from_previous) {
        problem.AddResidualBlock(ImuError::Create(*s.from_previous, o.gravity_W), nullptr,
                                 const_cast<double*>(previous->pose),
                                 const_cast<double*>(previous->speed_bias), s.pose, s.speed_bias);
      }
      previous = &s;
    }
  }
  if (window.bias_prior) {
    if (WindowState* state = window.find_pose(window.bias_prior->state_id)) {
      auto* prior = new BiasPriorError{window.bias_prior->mean, window.bias_prior->sigma.cwiseInverse()};
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<BiasPriorError, 6, 9>(prior), nullptr,
                               state->speed_bias);
    }
  }

  WindowOptimisationResult result;
  result.residual_blocks = problem.NumResidualBlocks();
  if (result.residual_blocks == 0) return result;
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_SCHUR;
  options.max_num_iterations = o.max_iterations;
  if (o.max_time_s > 0) options.max_solver_time_in_seconds = o.max_time_s;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  result.iterations = static_cast<int>(summary.iterations.size());
  result.initial_cost = summary.initial_cost;
  result.final_cost = summary.final_cost;
  return result;
}

double reprojection_error_px(const Window& window, const Landmark& landmark, const Observation& obs,
                             const WindowOptimisationOptions& o) {
  const Eigen::Isometry3d T_WS = window.states.at(obs.state_id).T_WS();
  const Eigen::Vector3d p_C = (T_WS * o.T_SC).inverse() * landmark.position();
  if (p_C.z() < 1e-3) return std::numeric_limits<double>::infinity();
  double error = (o.camera.project(p_C) - obs.uv).norm();
  if (obs.right_u >= 0) {
    const Eigen::Vector3d p_C2 = p_C - Eigen::Vector3d(o.camera.baseline_m, 0, 0);
    error = std::max(error, std::abs(o.camera.project(p_C2).x() - obs.right_u));
  }
  return error;
}

}  // namespace canopy::estimator::vio
