#include "canopy/estimator/vio/imu_initialisation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <utility>

namespace canopy::estimator::vio {
namespace {

// Samples at rest with a known attitude (roll, pitch, yaw) and gyroscope bias, noisy.
std::vector<ImuMeasurement> at_rest(const Eigen::Matrix3d& R_WS, const Eigen::Vector3d& gyro_bias,
                                    double noise) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, noise);
  std::vector<ImuMeasurement> samples;
  for (int k = 0; k < 200; ++k) {
    samples.push_back(
        {k * 5'000'000LL, gyro_bias + Eigen::Vector3d(n(rng), n(rng), n(rng)),
         R_WS.transpose() * Eigen::Vector3d(0, 0, 9.81) + Eigen::Vector3d(n(rng), n(rng), n(rng))});
  }
  return samples;
}

TEST(ImuInitialisation, AtRestFindsGravityAndTheGyroscopeBias) {
  const Eigen::Matrix3d R_WS =
      (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(-0.1, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  const Eigen::Vector3d bias(0.002, -0.02, 0.077);
  const InitialState s = initialise_from_imu(at_rest(R_WS, bias, 1e-3), 995'000'000, {});
  ASSERT_TRUE(s.ok) << s.reason;
  EXPECT_TRUE(s.static_start);
  // Gravity in S agrees; yaw is 0 by convention (W's x is the initial heading).
  const Eigen::Vector3d up_true = R_WS.transpose() * Eigen::Vector3d::UnitZ();
  EXPECT_LT((s.R_WS.transpose() * Eigen::Vector3d::UnitZ() - up_true).norm(), 1e-3);
  const Eigen::Vector3d heading = s.R_WS * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(heading.y(), 0.0, 1e-9);
  EXPECT_LT((s.gyro_bias - bias).norm(), 5e-4);
}

TEST(ImuInitialisation, AtRestTheGyroscopeBiasIsAsGoodAsTheMeanOfItsSamples) {
  // 1e-3 rad/s of noise: the mean of the 100 samples in the 0.5 s window is good to
  // 1e-4, and of the 13 before a frame at 60 ms (a simulator's first frame) to 2.8e-4.
  for (const auto& [frame_ns, samples] : {std::pair{495'000'000LL, 100}, std::pair{60'000'000LL, 13}}) {
    const InitialState s = initialise_from_imu(
        at_rest(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 1e-3), frame_ns, {});
    ASSERT_TRUE(s.ok) << s.reason;
    const double expected = 1e-3 / std::sqrt(samples);
    for (int k = 0; k < 3; ++k) {
      EXPECT_GT(s.gyro_bias_standard_error[k], 0.6 * expected) << samples << " samples, axis " << k;
      EXPECT_LT(s.gyro_bias_standard_error[k], 1.5 * expected) << samples << " samples, axis " << k;
    }
  }
}

TEST(ImuInitialisation, MovingLeavesTheBiasToTheOptimiser) {
  const InitialState s = initialise_from_imu(
      at_rest(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.01, 0, 0), 0.5), 995'000'000, {});
  ASSERT_TRUE(s.ok);
  EXPECT_FALSE(s.static_start);
  EXPECT_EQ(s.gyro_bias, Eigen::Vector3d::Zero());
  EXPECT_EQ(s.gyro_bias_standard_error, Eigen::Vector3d::Zero());
  EXPECT_LT((s.R_WS.transpose() * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ()).norm(), 0.1);
}

TEST(ImuInitialisation, WaitsForSamplesAndRejectsFreeFall) {
  const auto few =
      initialise_from_imu(at_rest(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 0), 20'000'000, {});
  EXPECT_FALSE(few.ok);
  EXPECT_NE(few.reason.find("waiting for IMU samples"), std::string::npos);
  std::vector<ImuMeasurement> falling(100);
  for (int k = 0; k < 100; ++k) falling[k].stamp_ns = k * 5'000'000LL;
  const auto fall = initialise_from_imu(falling, 495'000'000, {});
  EXPECT_FALSE(fall.ok);
  EXPECT_NE(fall.reason.find("free fall"), std::string::npos);
}

}  // namespace
}  // namespace canopy::estimator::vio
