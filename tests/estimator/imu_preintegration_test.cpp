#include "canopy/estimator/vio/imu_preintegration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "canopy/estimator/vio/so3.hpp"

namespace canopy::estimator::vio {
namespace {

const Eigen::Vector3d kGravity(0, 0, -9.81);

// A known smooth motion: constant body rate, position a sum of sines.
struct KnownMotion {
  Eigen::Vector3d body_rate{0.3, -0.2, 0.5};
  Eigen::Matrix3d R(double t) const { return exp_so3(body_rate * t); }
  Eigen::Vector3d p(double t) const { return {std::sin(t), std::cos(2 * t), 0.3 * t * t}; }
  Eigen::Vector3d v(double t) const { return {std::cos(t), -2 * std::sin(2 * t), 0.6 * t}; }
  Eigen::Vector3d a(double t) const { return {-std::sin(t), -4 * std::cos(2 * t), 0.6}; }
  Eigen::Vector3d specific_force(double t) const { return R(t).transpose() * (a(t) - kGravity); }
};

ImuPreintegration integrate(const KnownMotion& m, double t0, double t1, int steps, const Eigen::Vector3d& bg,
                            const Eigen::Vector3d& ba,
                            const Eigen::Vector3d& true_bg = Eigen::Vector3d::Zero(),
                            const Eigen::Vector3d& true_ba = Eigen::Vector3d::Zero()) {
  ImuPreintegration pre(bg, ba, ImuNoiseParameters{});
  const double dt = (t1 - t0) / steps;
  for (int k = 0; k < steps; ++k) {
    const double mid = t0 + (k + 0.5) * dt;  // the midpoint sample makes the scheme second order
    pre.integrate(m.body_rate + true_bg, m.specific_force(mid) + true_ba, dt);
  }
  return pre;
}

// Samples held constant over each step (Forster's scheme) are first order in dt: the
// prediction converges to the true state, halving its error when the rate doubles.
TEST(ImuPreintegration, ConvergesToTheKnownTrajectory) {
  const KnownMotion m;
  const double t0 = 0.4, t1 = 1.4;
  const NavState start{m.R(t0), m.p(t0), m.v(t0)};
  auto errors = [&](int steps) {
    const auto pre = integrate(m, t0, t1, steps, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    EXPECT_NEAR(pre.duration_s(), 1.0, 1e-9);
    const NavState end = predict(start, pre, kGravity, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    EXPECT_LT(log_so3(end.R_WS.transpose() * m.R(t1)).norm(), 1e-9);  // constant rate: exact
    return Eigen::Vector2d((end.v_W - m.v(t1)).norm(), (end.p_WS - m.p(t1)).norm());
  };
  const Eigen::Vector2d coarse = errors(2000), fine = errors(4000);
  EXPECT_LT(fine.maxCoeff(), 6e-4);  // 200 Hz IMU over 1 s: a few mm/s, as any first-order scheme
  EXPECT_NEAR(fine(0) / coarse(0), 0.5, 0.05);
  EXPECT_NEAR(fine(1) / coarse(1), 0.5, 0.05);
}

TEST(ImuPreintegration, RemovesTheBiasItIsGiven) {
  const KnownMotion m;
  const Eigen::Vector3d bg(0.01, -0.02, 0.015), ba(0.1, 0.05, -0.2);
  const auto biased = integrate(m, 0, 1, 2000, bg, ba, bg, ba);
  const auto clean = integrate(m, 0, 1, 2000, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  EXPECT_LT(log_so3(biased.delta_R().transpose() * clean.delta_R()).norm(), 1e-9);
  EXPECT_LT((biased.delta_v() - clean.delta_v()).norm(), 1e-9);
  EXPECT_LT((biased.delta_p() - clean.delta_p()).norm(), 1e-9);
}

// Each bias Jacobian column against a finite difference of re-integrated samples.
TEST(ImuPreintegration, BiasJacobiansMatchFiniteDifferences) {
  const KnownMotion m;
  const Eigen::Vector3d bg(0.01, -0.02, 0.015), ba(0.1, 0.05, -0.2);
  const auto base = integrate(m, 0, 1, 500, bg, ba);
  const double eps = 1e-6;
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(axis) * eps;
    const auto g = integrate(m, 0, 1, 500, bg + e, ba);
    const auto a = integrate(m, 0, 1, 500, bg, ba + e);
    const Eigen::Vector3d dR = log_so3(base.delta_R().transpose() * g.delta_R()) / eps;
    EXPECT_LT((dR - base.dR_dbg().col(axis)).norm(), 1e-4 * (1 + dR.norm())) << "dR/dbg axis " << axis;
    const Eigen::Vector3d dv_g = (g.delta_v() - base.delta_v()) / eps,
                          dv_a = (a.delta_v() - base.delta_v()) / eps;
    const Eigen::Vector3d dp_g = (g.delta_p() - base.delta_p()) / eps,
                          dp_a = (a.delta_p() - base.delta_p()) / eps;
    EXPECT_LT((dv_g - base.dv_dbg().col(axis)).norm(), 1e-4 * (1 + dv_g.norm())) << "dv/dbg axis " << axis;
    EXPECT_LT((dv_a - base.dv_dba().col(axis)).norm(), 1e-4 * (1 + dv_a.norm())) << "dv/dba axis " << axis;
    EXPECT_LT((dp_g - base.dp_dbg().col(axis)).norm(), 1e-4 * (1 + dp_g.norm())) << "dp/dbg axis " << axis;
    EXPECT_LT((dp_a - base.dp_dba().col(axis)).norm(), 1e-4 * (1 + dp_a.norm())) << "dp/dba axis " << axis;
  }
  // The first-order correction is what the optimiser uses: close for a small bias change.
  const Eigen::Vector3d dbg(2e-3, -1e-3, 1e-3), dba(0.02, -0.01, 0.03);
  const auto moved = integrate(m, 0, 1, 500, bg + dbg, ba + dba);
  EXPECT_LT(log_so3(base.corrected_delta_R(bg + dbg).transpose() * moved.delta_R()).norm(), 1e-5);
  EXPECT_LT((base.corrected_delta_v(bg + dbg, ba + dba) - moved.delta_v()).norm(), 1e-4);
  EXPECT_LT((base.corrected_delta_p(bg + dbg, ba + dba) - moved.delta_p()).norm(), 1e-4);
}

// The propagated covariance against the spread of many noisy integrations.
TEST(ImuPreintegration, CovarianceMatchesMonteCarlo) {
  const KnownMotion m;
  ImuNoiseParameters noise;
  noise.gyro_noise_density = 0.01;
  noise.accel_noise_density = 0.1;
  const int steps = 100, runs = 3000;
  const double dt = 0.005;
  const auto clean = integrate(m, 0, steps * dt, steps, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  Eigen::Matrix<double, 9, 9> sample = Eigen::Matrix<double, 9, 9>::Zero();
  ImuPreintegration::Matrix9d predicted;
  for (int run = 0; run < runs; ++run) {
    ImuPreintegration pre(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), noise);
    for (int k = 0; k < steps; ++k) {
      const Eigen::Vector3d ng(normal(rng), normal(rng), normal(rng)),
          na(normal(rng), normal(rng), normal(rng));
      pre.integrate(m.body_rate + ng * noise.gyro_noise_density / std::sqrt(dt),
                    m.specific_force((k + 0.5) * dt) + na * noise.accel_noise_density / std::sqrt(dt), dt);
    }
    Eigen::Matrix<double, 9, 1> e;
    e << log_so3(clean.delta_R().transpose() * pre.delta_R()), pre.delta_v() - clean.delta_v(),
        pre.delta_p() - clean.delta_p();
    sample += e * e.transpose() / runs;
    predicted = pre.covariance();
  }
  for (int i = 0; i < 9; ++i) {
    EXPECT_NEAR(sample(i, i), predicted(i, i), 0.1 * predicted(i, i)) << "diagonal " << i;
  }
  // The rotation–velocity coupling is there and has the right size.
  EXPECT_NEAR(sample(0, 4), predicted(0, 4), 0.15 * std::sqrt(predicted(0, 0) * predicted(4, 4)));
}

TEST(ImuNoiseParameters, RejectsNonPositiveDensities) {
  ImuNoiseParameters p;
  std::string error;
  EXPECT_TRUE(p.IsValid(&error));
  p.accel_random_walk = 0;
  EXPECT_FALSE(p.IsValid(&error));
  EXPECT_NE(error.find("> 0"), std::string::npos);
}

}  // namespace
}  // namespace canopy::estimator::vio
