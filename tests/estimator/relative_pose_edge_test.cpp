#include "canopy/estimator/slam/relative_pose_edge.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <random>

#include "canopy/estimator/vio/so3.hpp"

namespace canopy::estimator::slam {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

// Sub-pixel keypoints. At 1 px, landmarks 8 m away (2.3 px of disparity on this rig) are
// far from linear: the Monte-Carlo spread along the depth direction is 2.6 times the
// linearised one there, a limit of every edge linearised at one estimate.
constexpr double kSigmaPx = 0.5;

// Every landmark in, however loosely the two views fix its depth: the Monte-Carlo
// adjustments below use them all.
RelativePoseEdgeOptions every_landmark(double sigma_px = kSigmaPx, int min_landmarks = 3) {
  RelativePoseEdgeOptions o;
  o.sigma_px = sigma_px;
  o.max_relative_depth_sigma = 1e6;
  o.min_landmarks = min_landmarks;
  return o;
}

vio::StereoCamera camera() {
  vio::StereoCamera c;
  c.fx = c.fy = 190;
  c.cx = 159.5;
  c.cy = 119.5;
  c.baseline_m = 0.095;
  c.width = 320;
  c.height = 240;
  return c;
}

// The forest rig's camera: looking along the body's x axis (optical z forward, x right,
// y down), 5 cm ahead of the body's centre.
Isometry3d mount() {
  Isometry3d T_SC = Isometry3d::Identity();
  T_SC.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  T_SC.translation() = Vector3d(0.05, 0, 0);
  return T_SC;
}

Isometry3d pose(const Vector3d& p, double yaw, double pitch = 0) {
  Isometry3d T = Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw, Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Vector3d::UnitY()))
                   .toRotationMatrix();
  T.translation() = p;
  return T;
}

// [u, v, u_right] of a landmark seen from body pose T_WS.
Vector3d stereo_pixels(const Isometry3d& T_WS, const Vector3d& p_W) {
  const Vector3d p_C = (T_WS * mount()).inverse() * p_W;
  const vio::StereoCamera c = camera();
  return {c.fx * p_C.x() / p_C.z() + c.cx, c.fy * p_C.y() / p_C.z() + c.cy,
          c.fx * (p_C.x() - c.baseline_m) / p_C.z() + c.cx};
}

// Two keyframes 0.6 m apart, B turned by 8°, and 100 landmarks 2–8 m ahead that both see.
struct Scene {
  Isometry3d T_WA = pose({0, 0, 1.5}, 0), T_WB = pose({0.5, 0.3, 1.6}, 0.14, 0.03);
  std::vector<Vector3d> landmarks;
  std::vector<Vector3d> pixels_a, pixels_b;  // exact [u, v, u_right] in A and B
  explicit Scene(std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> depth(2, 8), across(-0.5, 0.5);
    while (landmarks.size() < 100) {
      const double x = depth(rng);
      const Vector3d p(x, across(rng) * x, 1.5 + across(rng) * 0.6 * x);
      const Vector3d a = stereo_pixels(T_WA, p), b = stereo_pixels(T_WB, p);
      const auto inside = [](const Vector3d& px) {
        return px.x() > 0 && px.x() < 320 && px.y() > 0 && px.y() < 240 && px.z() > 0;
      };
      if (inside(a) && inside(b)) {
        landmarks.push_back(p);
        pixels_a.push_back(a);
        pixels_b.push_back(b);
      }
    }
  }
  std::vector<CoObservation> observed(const std::vector<Vector3d>& points,
                                      const std::vector<Vector3d>& pixels_a,
                                      const std::vector<Vector3d>& pixels_b) const {
    std::vector<CoObservation> out;
    for (std::size_t k = 0; k < points.size(); ++k)
      out.push_back(
          {points[k], pixels_a[k].head<2>(), pixels_b[k].head<2>(), pixels_a[k].z(), pixels_b[k].z()});
    return out;
  }
};

Isometry3d perturbed(const Isometry3d& T, const Vector6& delta) {  // on the right, as the edge's r
  Isometry3d out = T;
  out.translation() += T.linear() * delta.head<3>();
  out.linear() = T.linear() * vio::exp_so3(delta.tail<3>());
  return out;
}

// Bundle adjustment of B's pose and the landmarks with A held, from noisy pixels, by
// Gauss–Newton with finite-difference Jacobians (independent of the edge's analytic ones).
Isometry3d adjusted_B(const Scene& scene, const std::vector<Vector3d>& pixels_a,
                      const std::vector<Vector3d>& pixels_b) {
  Isometry3d T_WB = scene.T_WB;
  std::vector<Vector3d> points = scene.landmarks;
  constexpr double h = 1e-6;
  for (int iteration = 0; iteration < 3; ++iteration) {
    Matrix6 reduced = Matrix6::Zero();
    Vector6 rhs = Vector6::Zero();
    std::vector<Eigen::Matrix3d> H_ll(points.size());
    std::vector<Eigen::Matrix<double, 6, 3>> H_pl(points.size());
    std::vector<Vector3d> g_l(points.size());
    for (std::size_t k = 0; k < points.size(); ++k) {
      const Vector3d r_a = pixels_a[k] - stereo_pixels(scene.T_WA, points[k]);
      const Vector3d r_b = pixels_b[k] - stereo_pixels(T_WB, points[k]);
      Eigen::Matrix3d Ja, Jb;
      Eigen::Matrix<double, 3, 6> Jp;
      for (int i = 0; i < 3; ++i) {
        Vector3d step = points[k];
        step(i) += h;
        Ja.col(i) = (stereo_pixels(scene.T_WA, step) - stereo_pixels(scene.T_WA, points[k])) / h;
        Jb.col(i) = (stereo_pixels(T_WB, step) - stereo_pixels(T_WB, points[k])) / h;
      }
      for (int i = 0; i < 6; ++i) {
        Vector6 d = Vector6::Zero();
        d(i) = h;
        Jp.col(i) = (stereo_pixels(perturbed(T_WB, d), points[k]) - stereo_pixels(T_WB, points[k])) / h;
      }
      H_ll[k] = Ja.transpose() * Ja + Jb.transpose() * Jb;
      H_pl[k] = Jp.transpose() * Jb;
      g_l[k] = Ja.transpose() * r_a + Jb.transpose() * r_b;
      const Eigen::Matrix3d H_ll_inverse = H_ll[k].inverse();
      reduced += Jp.transpose() * Jp - H_pl[k] * H_ll_inverse * H_pl[k].transpose();
      rhs += Jp.transpose() * r_b - H_pl[k] * H_ll_inverse * g_l[k];
    }
    const Vector6 delta = reduced.ldlt().solve(rhs);
    for (std::size_t k = 0; k < points.size(); ++k)
      points[k] += H_ll[k].inverse() * (g_l[k] - H_pl[k].transpose() * delta);
    T_WB = perturbed(T_WB, delta);
  }
  return T_WB;
}

// The acceptance of issue 18: the edge's information against the spread of the relative
// pose over repeated noisy observations (Monte Carlo), within 10 % in every direction.
TEST(RelativePoseEdge, ItsInformationMatchesAMonteCarloCovariance) {
  const Scene scene(7);
  const std::vector<Vector3d>& exact_a = scene.pixels_a;
  const std::vector<Vector3d>& exact_b = scene.pixels_b;
  const auto edge =
      marginalised_relative_pose(scene.T_WA, scene.T_WB, scene.observed(scene.landmarks, exact_a, exact_b),
                                 camera(), mount(), every_landmark());
  ASSERT_TRUE(edge.has_value());
  EXPECT_EQ(edge->landmarks, 100);
  EXPECT_TRUE(edge->T_AB.isApprox(scene.T_WA.inverse() * scene.T_WB, 1e-12));

  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0, kSigmaPx);
  constexpr int kTrials = 3000;
  Matrix6 second_moment = Matrix6::Zero();
  Vector6 sum = Vector6::Zero();
  for (int trial = 0; trial < kTrials; ++trial) {
    std::vector<Vector3d> a = exact_a, b = exact_b;
    for (auto* pixels : {&a, &b})
      for (Vector3d& px : *pixels) px += Vector3d(noise(rng), noise(rng), noise(rng));
    const Vector6 error = relative_pose_error(*edge, scene.T_WA.inverse() * adjusted_B(scene, a, b));
    second_moment += error * error.transpose();
    sum += error;
  }
  const Vector6 mean = sum / kTrials;
  const Matrix6 monte_carlo = second_moment / kTrials - mean * mean.transpose();
  // Whitened by the edge's covariance, the Monte-Carlo covariance is the identity.
  const Eigen::LLT<Matrix6> covariance(edge->information.inverse());
  const Matrix6 L_inverse = covariance.matrixL().solve(Matrix6::Identity());
  const Matrix6 whitened = L_inverse * monte_carlo * L_inverse.transpose();
  EXPECT_LT((whitened - Matrix6::Identity()).cwiseAbs().maxCoeff(), 0.1) << whitened;
}

TEST(RelativePoseEdge, ItsErrorIsTheRightPerturbationOfTheRelativePose) {
  const Scene scene(3);
  RelativePoseEdge edge;
  edge.T_AB = scene.T_WA.inverse() * scene.T_WB;
  Vector6 delta;
  delta << 0.01, -0.02, 0.005, 0.003, -0.001, 0.002;
  EXPECT_LT((relative_pose_error(edge, edge.T_AB)).norm(), 1e-12);
  EXPECT_LT((relative_pose_error(edge, perturbed(edge.T_AB, delta)) - delta).norm(), 1e-12);
}

TEST(RelativePoseEdge, LandmarksBehindACameraAreLeftOutAndTooFewGiveNoEdge) {
  const Scene scene(5);
  const std::vector<CoObservation> all = scene.observed(scene.landmarks, scene.pixels_a, scene.pixels_b);
  const std::vector<CoObservation> three(all.begin(), all.begin() + 3);
  const auto edge =
      marginalised_relative_pose(scene.T_WA, scene.T_WB, three, camera(), mount(), every_landmark());
  ASSERT_TRUE(edge.has_value());
  EXPECT_EQ(edge->landmarks, 3);
  std::vector<CoObservation> one_behind = three;
  one_behind[0].p_W = scene.T_WA * Vector3d(-3, 0, 1.5);  // behind both cameras
  EXPECT_FALSE(
      marginalised_relative_pose(scene.T_WA, scene.T_WB, one_behind, camera(), mount(), every_landmark()));
  // Two stereo landmarks leave the rotation about the line through them free: no edge,
  // whatever the minimum.
  const std::vector<CoObservation> two(all.begin(), all.begin() + 2);
  EXPECT_FALSE(marginalised_relative_pose(scene.T_WA, scene.T_WB, two, camera(), mount(),
                                          every_landmark(kSigmaPx, 1)));
  EXPECT_FALSE(
      marginalised_relative_pose(scene.T_WA, scene.T_WB, all, camera(), mount(), every_landmark(0.0)));
}

// B's observations at half weight (they stay in the estimator too): the edge's
// information lies between half and all of the full-weight one's, and a weight outside
// (0, 1] leaves the landmark out.
TEST(RelativePoseEdge, BsObservationsAtAShareOfTheirWeightGiveAnEdgeBetweenThatShareAndAll) {
  const Scene scene(6);
  std::vector<CoObservation> observations = scene.observed(scene.landmarks, scene.pixels_a, scene.pixels_b);
  const auto full =
      marginalised_relative_pose(scene.T_WA, scene.T_WB, observations, camera(), mount(), every_landmark());
  for (CoObservation& o : observations) o.weight_b = 0.5;
  const auto half =
      marginalised_relative_pose(scene.T_WA, scene.T_WB, observations, camera(), mount(), every_landmark());
  ASSERT_TRUE(full && half);
  const auto smallest_eigenvalue = [](const Matrix6& m) {
    return Eigen::SelfAdjointEigenSolver<Matrix6>(m).eigenvalues()(0);
  };
  const double scale = full->information.norm();
  EXPECT_GT(smallest_eigenvalue(full->information - half->information), -1e-9 * scale);
  EXPECT_GT(smallest_eigenvalue(half->information - 0.5 * full->information), -1e-9 * scale);
  EXPECT_GT((full->information - half->information).norm(), 0.05 * scale);  // not the same edge

  observations[0].weight_b = 0;
  observations[1].weight_b = 1.5;
  const auto without_two =
      marginalised_relative_pose(scene.T_WA, scene.T_WB, observations, camera(), mount(), every_landmark());
  ASSERT_TRUE(without_two);
  EXPECT_EQ(without_two->landmarks, half->landmarks - 2);
}

// With the default gate only landmarks whose depth the two views fix to 5 % enter: near
// ones. A landmark 25 m ahead (under 1 px of disparity here) is left out, one 2 m ahead in.
TEST(RelativePoseEdge, LandmarksWhoseDepthIsLooselyFixedAreLeftOut) {
  const Scene scene(7);
  const std::vector<CoObservation> all = scene.observed(scene.landmarks, scene.pixels_a, scene.pixels_b);
  RelativePoseEdgeOptions gated;
  gated.sigma_px = kSigmaPx;
  const auto edge = marginalised_relative_pose(scene.T_WA, scene.T_WB, all, camera(), mount(), gated);
  ASSERT_TRUE(edge.has_value());
  EXPECT_GT(edge->landmarks, 10);
  EXPECT_LT(edge->landmarks, 100);

  const auto single = [&](const Vector3d& p_A) {
    const Vector3d p_W = scene.T_WA * p_A;
    return scene.observed({p_W}, {stereo_pixels(scene.T_WA, p_W)}, {stereo_pixels(scene.T_WB, p_W)}).front();
  };
  const std::vector<CoObservation> near_and_far = {single(Vector3d(2, 0.3, 0)),
                                                   single(Vector3d(25, -1, 0.5))};
  gated.min_landmarks = 1;
  // One landmark leaves the relative pose free: count them through an edge that has enough.
  std::vector<CoObservation> with_near = all, with_far = all;
  with_near.push_back(near_and_far[0]);
  with_far.push_back(near_and_far[1]);
  EXPECT_EQ(
      marginalised_relative_pose(scene.T_WA, scene.T_WB, with_near, camera(), mount(), gated)->landmarks,
      edge->landmarks + 1);
  EXPECT_EQ(marginalised_relative_pose(scene.T_WA, scene.T_WB, with_far, camera(), mount(), gated)->landmarks,
            edge->landmarks);
  gated.max_relative_depth_sigma = 0;
  EXPECT_FALSE(marginalised_relative_pose(scene.T_WA, scene.T_WB, all, camera(), mount(), gated));
}

}  // namespace
}  // namespace canopy::estimator::slam
