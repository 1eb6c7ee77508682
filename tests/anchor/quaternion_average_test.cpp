#include "canopy/anchor/quaternion_average.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>
#include <vector>

namespace canopy::anchor {
namespace {

using Eigen::Quaterniond;

double angle_between(const Quaterniond& a, const Quaterniond& b) { return a.angularDistance(b); }

// Markley's definition, computed by a general eigen-decomposition.
Quaterniond reference_average(const std::vector<Quaterniond>& q, const std::vector<double>& w) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  for (std::size_t i = 0; i < q.size(); ++i) m += w[i] * q[i].coeffs() * q[i].coeffs().transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> solver(m);
  const Eigen::Vector4d v = solver.eigenvectors().col(3);  // the largest eigenvalue
  return Quaterniond(v.w(), v.x(), v.y(), v.z());
}

TEST(AverageRotation, OfEqualRotationsIsThatRotation) {
  const Quaterniond q(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  const std::vector<Quaterniond> qs(4, q);
  const std::vector<double> w{0.1, 0.2, 0.3, 0.4};
  EXPECT_LT(angle_between(average_rotation(qs, w), q), 1e-12);
}

TEST(AverageRotation, IsSignInvariant) {
  const Quaterniond a(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  const Quaterniond b(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
  const Quaterniond minus_b(-b.w(), -b.x(), -b.y(), -b.z());
  const std::vector<double> w{0.5, 0.5};
  const std::vector<Quaterniond> plus{a, b}, minus{a, minus_b};
  const Quaterniond expected(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()));
  EXPECT_LT(angle_between(average_rotation(plus, w), expected), 1e-12);
  EXPECT_LT(angle_between(average_rotation(minus, w), expected), 1e-12);
  // q and −q alone average to that rotation.
  const std::vector<Quaterniond> same{b, minus_b};
  EXPECT_LT(angle_between(average_rotation(same, w), b), 1e-12);
}

// Wide spreads (up to 0.8 rad) and the nearby rotations of drift corrections (up to 2°),
// where the iteration stops on its error bound.
TEST(AverageRotation, MatchesTheEigenvectorDefinitionForWeightedSpreads) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> axis(0, 1);
  std::uniform_real_distribution<double> weight(0.05, 1);
  for (int trial = 0; trial < 400; ++trial) {
    std::uniform_real_distribution<double> angle(0, trial < 200 ? 0.8 : 0.035);
    const Quaterniond centre = Quaterniond::UnitRandom();
    std::vector<Quaterniond> q;
    std::vector<double> w;
    for (int i = 0; i < 4; ++i) {
      Quaterniond r =
          centre * Quaterniond(Eigen::AngleAxisd(
                       angle(rng), Eigen::Vector3d(axis(rng), axis(rng), axis(rng)).normalized()));
      if (i % 2 == 1) r.coeffs() *= -1;  // signs must not matter
      q.push_back(r);
      w.push_back(weight(rng));
    }
    double sum = 0;
    for (const double x : w) sum += x;
    for (double& x : w) x /= sum;
    EXPECT_LT(angle_between(average_rotation(q, w), reference_average(q, w)), 1e-9) << trial;
  }
}

TEST(AverageRotation, RejectsMismatchedInput) {
  const std::vector<Quaterniond> q{Quaterniond::Identity()};
  const std::vector<double> w{0.5, 0.5};
  EXPECT_THROW(average_rotation(q, w), std::invalid_argument);
  EXPECT_THROW(average_rotation({}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace canopy::anchor
