// A small dense QP solver for   minimise ½ uᵀH u + fᵀu   subject to   lo ≤ u ≤ hi,
// H symmetric positive definite: projected Newton on the free variables with an
// Armijo line search along the projection arc (Bertsekas 1982, "Projected Newton
// methods for optimization problems with simple constraints"). Made for the MPC's
// per-axis problems (tens of variables), warm-started from the previous solution.
// Debian 12 ships no QP solver; this one is tested against closed-form and
// brute-force active-set solutions.
#pragma once

#include <Eigen/Core>

namespace canopy::mpc {

struct BoxQpResult {
  Eigen::VectorXd u;
  int iterations = 0;
  bool converged = false;  // KKT conditions hold to the tolerance
};

BoxQpResult solve_box_qp(const Eigen::MatrixXd& H, const Eigen::VectorXd& f, const Eigen::VectorXd& lo,
                         const Eigen::VectorXd& hi, const Eigen::VectorXd& warm_start,
                         int max_iterations = 50, double tolerance = 1e-9);

}  // namespace canopy::mpc
