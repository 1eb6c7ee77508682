// The closed-form loop correction: the current state lands where the loop measured it,
// the states between share the correction, and a loop drift cannot explain is refused.
#include "canopy/estimator/slam/loop_correction.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <iostream>

#include "canopy/estimator/vio/so3.hpp"

namespace canopy::estimator::slam {
namespace {

// Out 20 m, a half turn of radius 2 m, back 20 m (the paper's out-and-back, 46 m in
// 0.5 m steps), and its estimate as odometry drifts: every step's motion 1 % too long,
// slipping 0.5 % sideways and turning 0.1°/m too much, composed from the first state on.
struct Loop {
  std::vector<Eigen::Isometry3d> truth, estimate;
  Loop() {
    auto add = [&](const Eigen::Vector3d& p, double yaw) {
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.translation() = p;
      T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      truth.push_back(T);
    };
    for (int k = 0; k <= 40; ++k) add({0.5 * k, 0, 1.5}, 0);
    for (int k = 1; k < 12; ++k) {
      const double a = M_PI * k / 12;
      add({20 + 2 * std::sin(a), 2 - 2 * std::cos(a), 1.5}, a);
    }
    for (int k = 0; k <= 40; ++k) add({20 - 0.5 * k, 4, 1.5}, M_PI);
    estimate.push_back(truth.front());
    for (std::size_t k = 1; k < truth.size(); ++k) {
      Eigen::Isometry3d step = truth[k - 1].inverse() * truth[k];
      const double length = step.translation().norm();
      step.translation() = 1.01 * step.translation() + Eigen::Vector3d(0, 0.005 * length, 0);
      step.linear() =
          Eigen::AngleAxisd(0.1 * length * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
          step.linear();
      estimate.push_back(estimate.back() * step);
    }
  }
};

double max_position_error(const std::vector<Eigen::Isometry3d>& a, const std::vector<Eigen::Isometry3d>& b) {
  double e = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
    e = std::max(e, (a[k].translation() - b[k].translation()).norm());
  return e;
}

TEST(LoopCorrection, PutsTheCurrentStateWhereTheLoopSaysAndBendsTheStatesBetween) {
  const Loop loop;
  const LoopCorrection c = correct_loop(loop.estimate, loop.truth.back(), {});
  ASSERT_TRUE(c.accepted) << c.refusal;
  EXPECT_NEAR(c.distance_m, 46.3, 0.5);
  EXPECT_NEAR(c.position_error_m,
              (loop.estimate.back().translation() - loop.truth.back().translation()).norm(), 1e-12);
  EXPECT_TRUE(c.chain.front().isApprox(loop.estimate.front(), 0.0));  // the revisited keyframe stays
  EXPECT_TRUE(c.chain.back().isApprox(loop.truth.back(), 1e-12));
  const double before = max_position_error(loop.estimate, loop.truth);
  const double after = max_position_error(c.chain, loop.truth);
  std::cout << "largest position error " << before << " m before, " << after << " m after\n";
  EXPECT_GT(before, 0.3);
  EXPECT_LT(after, 0.3 * before) << before << " m before";
  // The rotation evenly: half way along, half the heading correction.
  const std::size_t mid = loop.truth.size() / 2, end = loop.truth.size() - 1;
  const double heading_error_mid =
      vio::log_so3(c.chain[mid].linear() * loop.estimate[mid].linear().transpose()).z();
  const double heading_error_end =
      vio::log_so3(c.chain[end].linear() * loop.estimate[end].linear().transpose()).z();
  EXPECT_NEAR(heading_error_mid, double(mid) / double(end) * heading_error_end, 1e-9);
}

TEST(LoopCorrection, AnErrorlessLoopMovesNothing) {
  const Loop loop;
  const LoopCorrection c = correct_loop(loop.truth, loop.truth.back(), {});
  ASSERT_TRUE(c.accepted);
  EXPECT_LT(max_position_error(c.chain, loop.truth), 1e-12);
}

TEST(LoopCorrection, RefusesAnErrorDriftCannotExplain) {
  const Loop loop;
  Eigen::Isometry3d far = loop.truth.back();
  far.translation().x() += 5;  // 5 m after 46 m: a false loop
  const LoopCorrection c = correct_loop(loop.estimate, far, {});
  EXPECT_FALSE(c.accepted);
  EXPECT_THAT(c.refusal, ::testing::HasSubstr("exceeds the drift budget (2.3"));
  EXPECT_TRUE(c.chain.empty());
  Eigen::Isometry3d turned = loop.truth.back();
  turned.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix() * turned.linear();
  EXPECT_FALSE(correct_loop(loop.estimate, turned, {}).accepted);  // 17° after 46 m
  EXPECT_THROW(correct_loop({loop.truth.front()}, loop.truth.back(), {}), std::invalid_argument);
  LoopCorrectionOptions o;
  o.max_drift_fraction = -1;
  EXPECT_THROW(correct_loop(loop.estimate, loop.truth.back(), o), std::invalid_argument);
}

}  // namespace
}  // namespace canopy::estimator::slam
