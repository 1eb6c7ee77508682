// The background optimisation after a loop (the paper's Section III-C, OKVIS2's
// background loop optimisation, reduced to the keyframes' poses): every kept keyframe
// is a node, consecutive keyframes are tied by the relative motion the odometry
// estimated, and every accepted loop by the relative motion its verification measured.
// Only yaw and position are optimised, the four directions visual-inertial odometry
// drifts in; roll and pitch stay the estimator's (gravity makes them observable). The
// oldest keyframe is the gauge.
//
// An odometry edge's uncertainty grows with the distance it spans (drift is a random
// walk along the path: variance ∝ distance); a loop's comes from its verification. As
// OKVIS2 does, the loops are first weighted up for a few iterations, so that the chain
// bends to them as a whole, then released to their own weight until convergence. A
// solution that leaves a loop's residual implausible under its noise (χ², 4 dof) says
// the loop does not fit the rest of the graph: it is refused.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "canopy/fields.hpp"

namespace canopy::estimator::slam {

struct PoseGraphOptions {
  // Odometry edges: σ² = min² + per_sqrt_m² · distance.
  double odometry_position_sigma_per_sqrt_m = 0.1;  // [m/√m]
  double odometry_yaw_sigma_deg_per_sqrt_m = 0.5;   // [deg/√m]
  double odometry_min_position_sigma_m = 0.005;
  double odometry_min_yaw_sigma_deg = 0.02;
  // Loop edges: their verification's σ, but never tighter than these.
  double loop_min_position_sigma_m = 0.05;
  double loop_min_yaw_sigma_deg = 0.3;
  double loop_weight_up = 10;      // loop σ divided by this in the first stage
  int weighted_up_iterations = 5;  // Gauss–Newton iterations of the first stage
  int max_iterations = 30;         // of the second stage
  double max_loop_chi2 = 18.47;    // χ², 4 dof, 99.9 %: a loop's residual after the solve
  bool IsValid(std::string* error) const;
  template <class Visit>
  void visit_fields(Visit&& visit) {
    visit(field("odometry_position_sigma_per_sqrt_m", odometry_position_sigma_per_sqrt_m,
                "odometry position drift [m per √m travelled]", Bounds::range(1e-6, 10)));
    visit(field("odometry_yaw_sigma_deg_per_sqrt_m", odometry_yaw_sigma_deg_per_sqrt_m,
                "odometry heading drift [deg per √m travelled]", Bounds::range(1e-6, 90)));
    visit(field("loop_min_position_sigma_m", loop_min_position_sigma_m, "smallest position σ of a loop [m]",
                Bounds::range(1e-6, 10)));
    visit(field("loop_min_yaw_sigma_deg", loop_min_yaw_sigma_deg, "smallest yaw σ of a loop [deg]",
                Bounds::range(1e-6, 90)));
    visit(field("loop_weight_up", loop_weight_up, "loops' σ divided by this in the first iterations",
                Bounds::range(1, 1e6)));
    visit(field("weighted_up_iterations", weighted_up_iterations, "iterations with the loops weighted up",
                Bounds::range(0, 100)));
    visit(field("max_iterations", max_iterations, "iterations with the loops at their weight",
                Bounds::range(1, 1000)));
    visit(field("max_loop_chi2", max_loop_chi2, "largest χ² (4 dof) of a loop's residual after the solve",
                Bounds::range(0.1, 1e6)));
  }
};

struct PoseGraphNode {
  std::uint64_t id = 0;
  Eigen::Isometry3d T_WS = Eigen::Isometry3d::Identity();  // the current estimate
};

// B's body pose in A's, as the odometry estimated it or a loop measured it.
struct PoseGraphEdge {
  std::uint64_t from = 0, to = 0;
  Eigen::Isometry3d T_AB = Eigen::Isometry3d::Identity();
  // Loops: the verification's standard deviations of position and yaw.
  double position_sigma_m = 0, yaw_sigma_rad = 0;
  bool loop = false;
};

struct PoseGraph {
  std::vector<PoseGraphNode> nodes;  // by increasing id; the first is the gauge
  std::vector<PoseGraphEdge> edges;
};

struct PoseGraphSolution {
  bool accepted = false;
  std::string refusal;                  // why not, in words (empty when accepted)
  std::vector<Eigen::Isometry3d> T_WS;  // the optimised poses, in the order of the nodes
  double worst_loop_chi2 = 0;           // of the loops' residuals after the solve
  std::uint64_t worst_loop_from = 0, worst_loop_to = 0;
  int iterations = 0;
  double initial_cost = 0, final_cost = 0;  // ½ Σ of the whitened residuals² (loops at their weight)
};

// Throws std::invalid_argument on invalid options, nodes out of order, or an edge whose
// ends are not nodes.
PoseGraphSolution optimise_pose_graph(const PoseGraph& graph, const PoseGraphOptions& options);

}  // namespace canopy::estimator::slam
