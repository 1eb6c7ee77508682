#include "canopy/estimator/slam/pose_graph.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

#include "canopy/estimator/vio/so3.hpp"

namespace canopy::estimator::slam {

namespace {

Eigen::Matrix3d yaw_rotation(double yaw) { return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).matrix(); }

// A node's unknowns: position and yaw; its roll and pitch (the tilt, R_WS with its yaw
// removed) stay fixed.
struct NodeState {
  std::array<double, 3> position{};
  double yaw = 0;
  Eigen::Matrix3d tilt = Eigen::Matrix3d::Identity();
};

// r = [R_Aᵀ(p_B − p_A) − t̂; ψ_B − ψ_A − ψ̂], whitened and multiplied by *scale.
struct EdgeError {
  Eigen::Matrix3d tilt_A;
  Eigen::Vector3d t_AB;
  double yaw_AB = 0;  // unwrapped against the initial estimates
  double position_sigma = 1, yaw_sigma = 1;
  const double* scale = nullptr;

  template <class T>
  bool operator()(const T* p_A, const T* yaw_A, const T* p_B, const T* yaw_B, T* residual) const {
    const T c = ceres::cos(yaw_A[0]), s = ceres::sin(yaw_A[0]);
    const T d[3] = {p_B[0] - p_A[0], p_B[1] - p_A[1], p_B[2] - p_A[2]};
    // R_Aᵀ d = tiltᵀ Rz(ψ_A)ᵀ d
    const T yawed[3] = {c * d[0] + s * d[1], -s * d[0] + c * d[1], d[2]};
    for (int i = 0; i < 3; ++i) {
      const T in_A = tilt_A(0, i) * yawed[0] + tilt_A(1, i) * yawed[1] + tilt_A(2, i) * yawed[2];
      residual[i] = (in_A - t_AB[i]) * (*scale / position_sigma);
    }
    residual[3] = (yaw_B[0] - yaw_A[0] - yaw_AB) * (*scale / yaw_sigma);
    return true;
  }
};

double chi2_of(const EdgeError& error, const NodeState& a, const NodeState& b) {
  std::array<double, 4> r{};
  error(a.position.data(), &a.yaw, b.position.data(), &b.yaw, r.data());
  return r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3];
}

}  // namespace

bool PoseGraphOptions::IsValid(std::string* error) const {
  const auto fail = [error](const char* what, auto value) {
    return invalid(error, "PoseGraphOptions: ", what, ", got ", value);
  };
  if (!(odometry_position_sigma_per_sqrt_m > 0))
    return fail("odometry_position_sigma_per_sqrt_m must be > 0", odometry_position_sigma_per_sqrt_m);
  if (!(odometry_yaw_sigma_deg_per_sqrt_m > 0))
    return fail("odometry_yaw_sigma_deg_per_sqrt_m must be > 0", odometry_yaw_sigma_deg_per_sqrt_m);
  if (!(odometry_min_position_sigma_m > 0))
    return fail("odometry_min_position_sigma_m must be > 0", odometry_min_position_sigma_m);
  if (!(odometry_min_yaw_sigma_deg > 0))
    return fail("odometry_min_yaw_sigma_deg must be > 0", odometry_min_yaw_sigma_deg);
  if (!(loop_min_position_sigma_m > 0))
    return fail("loop_min_position_sigma_m must be > 0", loop_min_position_sigma_m);
  if (!(loop_min_yaw_sigma_deg > 0))
    return fail("loop_min_yaw_sigma_deg must be > 0", loop_min_yaw_sigma_deg);
  if (!(loop_weight_up >= 1)) return fail("loop_weight_up must be >= 1", loop_weight_up);
  if (weighted_up_iterations < 0) return fail("weighted_up_iterations must be >= 0", weighted_up_iterations);
  if (max_iterations < 1) return fail("max_iterations must be >= 1", max_iterations);
  if (!(max_loop_chi2 > 0)) return fail("max_loop_chi2 must be > 0", max_loop_chi2);
  return true;
}

PoseGraphSolution optimise_pose_graph(const PoseGraph& graph, const PoseGraphOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  std::map<std::uint64_t, std::size_t> index;
  std::vector<NodeState> nodes(graph.nodes.size());
  for (std::size_t k = 0; k < graph.nodes.size(); ++k) {
    const PoseGraphNode& n = graph.nodes[k];
    if (k > 0 && n.id <= graph.nodes[k - 1].id)
      throw std::invalid_argument("optimise_pose_graph: node " + std::to_string(n.id) +
                                  " is not after node " + std::to_string(graph.nodes[k - 1].id));
    index[n.id] = k;
    const Eigen::Vector3d p = n.T_WS.translation();
    nodes[k].position = {p.x(), p.y(), p.z()};
    nodes[k].yaw = vio::yaw_of(n.T_WS.linear());
    nodes[k].tilt = yaw_rotation(-nodes[k].yaw) * n.T_WS.linear();
  }
  const auto node_of = [&](std::uint64_t id) -> std::size_t {
    const auto it = index.find(id);
    if (it == index.end())
      throw std::invalid_argument("optimise_pose_graph: an edge ends at keyframe " + std::to_string(id) +
                                  ", which is not a node");
    return it->second;
  };

  double loop_scale = 1, unit_scale = 1;
  std::vector<std::array<std::size_t, 2>> ends;
  std::vector<EdgeError> errors;
  std::vector<std::size_t> loops;
  for (const PoseGraphEdge& e : graph.edges) {
    const std::size_t a = node_of(e.from), b = node_of(e.to);
    const Eigen::Matrix3d R_A = graph.nodes[a].T_WS.linear();
    const double measured_yaw = vio::yaw_of(R_A * e.T_AB.linear()) - vio::yaw_of(R_A);
    const double initial_yaw = nodes[b].yaw - nodes[a].yaw;
    EdgeError err{nodes[a].tilt, e.T_AB.translation(),
                  initial_yaw - std::remainder(initial_yaw - measured_yaw, 2 * M_PI)};
    if (e.loop) {
      err.position_sigma = std::max(e.position_sigma_m, options.loop_min_position_sigma_m);
      err.yaw_sigma = std::max(e.yaw_sigma_rad, options.loop_min_yaw_sigma_deg * M_PI / 180);
      err.scale = &loop_scale;
      loops.push_back(errors.size());
    } else {
      const double distance = e.T_AB.translation().norm();
      const double q_p = options.odometry_position_sigma_per_sqrt_m;
      const double q_yaw = options.odometry_yaw_sigma_deg_per_sqrt_m * M_PI / 180;
      const double min_yaw = options.odometry_min_yaw_sigma_deg * M_PI / 180;
      err.position_sigma =
          std::sqrt(std::pow(options.odometry_min_position_sigma_m, 2) + q_p * q_p * distance);
      err.yaw_sigma = std::sqrt(min_yaw * min_yaw + q_yaw * q_yaw * distance);
      err.scale = &unit_scale;
    }
    ends.push_back({a, b});
    errors.push_back(err);
  }

  PoseGraphSolution solution;
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  for (std::size_t k = 0; k < errors.size(); ++k) {
    NodeState& a = nodes[ends[k][0]];
    NodeState& b = nodes[ends[k][1]];
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<EdgeError, 4, 3, 1, 3, 1>(new EdgeError(errors[k])), nullptr,
        a.position.data(), &a.yaw, b.position.data(), &b.yaw);
  }
  const auto cost = [&] {
    double c = 0;
    problem.Evaluate(ceres::Problem::EvaluateOptions(), &c, nullptr, nullptr, nullptr);
    return c;
  };
  if (!nodes.empty() && problem.HasParameterBlock(nodes.front().position.data())) {
    problem.SetParameterBlockConstant(nodes.front().position.data());
    problem.SetParameterBlockConstant(&nodes.front().yaw);
  }
  solution.initial_cost = errors.empty() ? 0 : cost();
  if (!errors.empty()) {
    ceres::Solver::Options solver;
    solver.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    solver.num_threads = 1;
    solver.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    if (options.weighted_up_iterations > 0 && !loops.empty()) {
      loop_scale = options.loop_weight_up;
      solver.max_num_iterations = options.weighted_up_iterations;
      ceres::Solve(solver, &problem, &summary);
      solution.iterations += static_cast<int>(summary.iterations.size());
      loop_scale = 1;
    }
    solver.max_num_iterations = options.max_iterations;
    ceres::Solve(solver, &problem, &summary);
    solution.iterations += static_cast<int>(summary.iterations.size());
    if (summary.termination_type == ceres::FAILURE) {
      solution.refusal = "the solver failed: " + summary.message;
      return solution;
    }
    solution.final_cost = cost();
  }
  for (const std::size_t k : loops) {
    const double chi2 = chi2_of(errors[k], nodes[ends[k][0]], nodes[ends[k][1]]);
    if (chi2 <= solution.worst_loop_chi2) continue;
    solution.worst_loop_chi2 = chi2;
    solution.worst_loop_from = graph.nodes[ends[k][0]].id;
    solution.worst_loop_to = graph.nodes[ends[k][1]].id;
  }
  if (solution.worst_loop_chi2 > options.max_loop_chi2) {
    std::ostringstream why;
    why << "the loop from keyframe " << solution.worst_loop_to << " to " << solution.worst_loop_from
        << " does not fit the graph: its residual's chi2 " << solution.worst_loop_chi2 << " exceeds "
        << options.max_loop_chi2;
    solution.refusal = why.str();
    return solution;
  }
  solution.T_WS.reserve(nodes.size());
  for (const NodeState& n : nodes) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = yaw_rotation(n.yaw) * n.tilt;
    T.translation() = Eigen::Vector3d(n.position[0], n.position[1], n.position[2]);
    solution.T_WS.push_back(T);
  }
  solution.accepted = true;
  return solution;
}

}  // namespace canopy::estimator::slam
