#include "canopy/mpc/box_qp.hpp"

#include <Eigen/Cholesky>
#include <vector>

namespace canopy::mpc {

namespace {

double objective(const Eigen::MatrixXd& H, const Eigen::VectorXd& f, const Eigen::VectorXd& u) {
  return 0.5 * u.dot(H * u) + f.dot(u);
}

}  // namespace

BoxQpResult solve_box_qp(const Eigen::MatrixXd& H, const Eigen::VectorXd& f, const Eigen::VectorXd& lo,
                         const Eigen::VectorXd& hi, const Eigen::VectorXd& warm_start, int max_iterations,
                         double tolerance) {
  const Eigen::Index n = f.size();
  BoxQpResult result;
  const Eigen::VectorXd start = warm_start.size() == n ? warm_start : Eigen::VectorXd::Zero(n);
  result.u = start.cwiseMax(lo).cwiseMin(hi);
  Eigen::VectorXd& u = result.u;
  const double bound_slack = 1e-12;
  for (result.iterations = 0; result.iterations < max_iterations; ++result.iterations) {
    const Eigen::VectorXd g = H * u + f;
    // Bound variables the gradient pushes outward stay fixed; the rest are free.
    std::vector<Eigen::Index> free;
    double kkt = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const bool at_lower = u[i] <= lo[i] + bound_slack && g[i] > 0;
      const bool at_upper = u[i] >= hi[i] - bound_slack && g[i] < 0;
      if (!at_lower && !at_upper) {
        free.push_back(i);
        kkt = std::max(kkt, std::abs(g[i]));
      }
    }
    if (kkt <= tolerance * (1.0 + f.lpNorm<Eigen::Infinity>())) {
      result.converged = true;
      return result;
    }
    // Newton direction on the free variables.
    const auto m = static_cast<Eigen::Index>(free.size());
    Eigen::MatrixXd H_free(m, m);
    Eigen::VectorXd g_free(m);
    for (Eigen::Index a = 0; a < m; ++a) {
      g_free[a] = g[free[static_cast<std::size_t>(a)]];
      for (Eigen::Index b = 0; b < m; ++b)
        H_free(a, b) = H(free[static_cast<std::size_t>(a)], free[static_cast<std::size_t>(b)]);
    }
    const Eigen::VectorXd step_free = H_free.llt().solve(-g_free);
    Eigen::VectorXd direction = Eigen::VectorXd::Zero(n);
    for (Eigen::Index a = 0; a < m; ++a) direction[free[static_cast<std::size_t>(a)]] = step_free[a];
    // Armijo backtracking along the projected path.
    const double current = objective(H, f, u);
    double alpha = 1.0;
    Eigen::VectorXd candidate;
    for (int halvings = 0; halvings < 40; ++halvings, alpha *= 0.5) {
      candidate = (u + alpha * direction).cwiseMax(lo).cwiseMin(hi);
      if (objective(H, f, candidate) <= current + 1e-4 * g.dot(candidate - u)) break;
    }
    if ((candidate - u).lpNorm<Eigen::Infinity>() < 1e-15) break;  // no progress possible
    u = candidate;
  }
  const Eigen::VectorXd g = H * u + f;
  double kkt = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const bool held = (u[i] <= lo[i] + bound_slack && g[i] > 0) || (u[i] >= hi[i] - bound_slack && g[i] < 0);
    if (!held) kkt = std::max(kkt, std::abs(g[i]));
  }
  result.converged = kkt <= tolerance * (1.0 + f.lpNorm<Eigen::Infinity>());
  return result;
}

}  // namespace canopy::mpc
