#include "canopy/mpc/box_qp.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <limits>
#include <random>

namespace canopy::mpc {
namespace {

Eigen::MatrixXd random_spd(int n, std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd M(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) M(i, j) = normal(rng);
  return M * M.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
}

double objective(const Eigen::MatrixXd& H, const Eigen::VectorXd& f, const Eigen::VectorXd& u) {
  return 0.5 * u.dot(H * u) + f.dot(u);
}

// Every assignment of each variable to {lower bound, upper bound, free}: the best feasible one.
Eigen::VectorXd brute_force(const Eigen::MatrixXd& H, const Eigen::VectorXd& f, const Eigen::VectorXd& lo,
                            const Eigen::VectorXd& hi) {
  const int n = static_cast<int>(f.size());
  int patterns = 1;
  for (int i = 0; i < n; ++i) patterns *= 3;
  double best = std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_u;
  for (int p = 0; p < patterns; ++p) {
    Eigen::VectorXd u = Eigen::VectorXd::Zero(n);
    std::vector<int> free;
    for (int i = 0, code = p; i < n; ++i, code /= 3) {
      if (code % 3 == 0) u[i] = lo[i];
      if (code % 3 == 1) u[i] = hi[i];
      if (code % 3 == 2) free.push_back(i);
    }
    if (!free.empty()) {
      const int m = static_cast<int>(free.size());
      Eigen::MatrixXd Hf(m, m);
      Eigen::VectorXd rhs(m);
      for (int a = 0; a < m; ++a) {
        rhs[a] = -f[free[a]];
        for (int i = 0; i < n; ++i) {
          if (std::find(free.begin(), free.end(), i) == free.end()) rhs[a] -= H(free[a], i) * u[i];
        }
        for (int b = 0; b < m; ++b) Hf(a, b) = H(free[a], free[b]);
      }
      const Eigen::VectorXd x = Hf.llt().solve(rhs);
      for (int a = 0; a < m; ++a) u[free[a]] = x[a];
    }
    if ((u.array() < lo.array() - 1e-12).any() || (u.array() > hi.array() + 1e-12).any()) continue;
    if (const double value = objective(H, f, u); value < best) {
      best = value;
      best_u = u;
    }
  }
  return best_u;
}

TEST(BoxQp, UnconstrainedMatchesClosedForm) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 10;
    const Eigen::MatrixXd H = random_spd(n, rng);
    Eigen::VectorXd f(n);
    for (int i = 0; i < n; ++i) f[i] = normal(rng);
    const Eigen::VectorXd inf = Eigen::VectorXd::Constant(n, 1e30);
    const auto result = solve_box_qp(H, f, -inf, inf, Eigen::VectorXd::Zero(n));
    EXPECT_TRUE(result.converged);
    EXPECT_LT((result.u - H.llt().solve(-f)).norm(), 1e-9);
  }
}

// Small constrained problems against exhaustive enumeration of active sets.
TEST(BoxQp, ConstrainedMatchesBruteForce) {
  std::mt19937_64 rng(2);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + trial % 5;
    const Eigen::MatrixXd H = random_spd(n, rng);
    Eigen::VectorXd f(n), lo(n), hi(n);
    for (int i = 0; i < n; ++i) {
      f[i] = 3 * normal(rng);
      lo[i] = -std::abs(normal(rng));
      hi[i] = std::abs(normal(rng));
    }
    const auto result = solve_box_qp(H, f, lo, hi, Eigen::VectorXd::Zero(n));
    const Eigen::VectorXd expected = brute_force(H, f, lo, hi);
    EXPECT_TRUE(result.converged) << trial;
    EXPECT_NEAR(objective(H, f, result.u), objective(H, f, expected), 1e-9) << trial;
    EXPECT_LT((result.u - expected).norm(), 1e-6) << trial;
  }
}

// A warm start at the solution converges at once.
TEST(BoxQp, WarmStartAtTheSolution) {
  std::mt19937_64 rng(3);
  const Eigen::MatrixXd H = random_spd(6, rng);
  const Eigen::VectorXd f = Eigen::VectorXd::Constant(6, 5.0), lo = -Eigen::VectorXd::Ones(6),
                        hi = Eigen::VectorXd::Ones(6);
  const auto cold = solve_box_qp(H, f, lo, hi, Eigen::VectorXd::Zero(6));
  const auto warm = solve_box_qp(H, f, lo, hi, cold.u);
  EXPECT_EQ(warm.iterations, 0);
  EXPECT_TRUE(warm.converged);
}

}  // namespace
}  // namespace canopy::mpc
