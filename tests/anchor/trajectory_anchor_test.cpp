#include "canopy/anchor/trajectory_anchor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace canopy::anchor {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

Isometry3d pose(double x, double y, double yaw) {
  Isometry3d T = Isometry3d::Identity();
  T.translation() = Vector3d(x, y, 1.5);
  T.linear() = Eigen::AngleAxisd(yaw, Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

// Keyframes every metre along x, as estimated with a drift that grows along the path:
// the estimate of keyframe k is D(k) · truth with D(x) a yaw of 0.001 rad (about the
// start) and a shift of 0.01 m in y per metre travelled — after 50 m, 1.3 m and 3°.
Isometry3d drift(double x) {
  Isometry3d D = Isometry3d::Identity();
  D.linear() = Eigen::AngleAxisd(0.001 * x, Vector3d::UnitZ()).toRotationMatrix();
  D.translation() = Vector3d(0, 0.01 * x, 0);
  return D;
}

std::vector<EstimatedState> keyframes(bool drifted, int count = 51) {
  std::vector<EstimatedState> states;
  for (int k = 0; k < count; ++k)
    states.push_back(
        {static_cast<std::uint64_t>(k), (drifted ? drift(k) : Isometry3d::Identity()) * pose(k, 0, 0), true});
  return states;
}

// A reference 0.5 m beside the path, every 0.1 m, planned in the drifted estimate.
std::vector<ReferenceState> reference_in(const std::function<Isometry3d(double)>& frame) {
  std::vector<ReferenceState> out;
  for (int i = 0; i <= 500; ++i) {
    const double x = 0.1 * i;
    ReferenceState r;
    r.t = 0.05 * i;
    const Isometry3d T = frame(x) * pose(x, 0.5, 0);
    r.position = T.translation();
    r.orientation = Eigen::Quaterniond(T.linear());
    r.velocity = T.linear() * Vector3d(2, 0, 0);
    r.acceleration = T.linear() * Vector3d(0, 0.3, 0);
    out.push_back(r);
  }
  return out;
}

std::vector<std::uint64_t> ids_of(const std::vector<EstimatedState>& states) {
  std::vector<std::uint64_t> ids;
  for (const auto& s : states) ids.push_back(s.id);
  return ids;
}

// The largest distance between `out` and `expected` over their states from `from` on.
double max_position_error(const std::vector<ReferenceState>& out, const std::vector<ReferenceState>& expected,
                          std::size_t from = 0) {
  double error = 0;
  for (std::size_t j = from; j < out.size(); ++j)
    error = std::max(error, (out[j].position - expected[j].position).norm());
  return error;
}

std::unique_ptr<TrajectoryAnchor> anchor(Strategy strategy) {
  AnchorOptions o;
  o.strategy = strategy;
  return make_anchor(o);
}

TEST(InverseDistanceWeights, SumToOneAndStayFiniteOnTopOfAnAnchor) {
  const auto w = inverse_distance_weights({0.0, 1.0, 2.0, 4.0}, 1e-3);
  double sum = 0;
  for (const double x : w) {
    EXPECT_TRUE(std::isfinite(x));
    sum += x;
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_GT(w[0], 0.99);
  const auto equal = inverse_distance_weights({2.0, 2.0}, 1e-3);
  EXPECT_DOUBLE_EQ(equal[0], 0.5);
}

// Every anchor moved by one rigid transform: elastic and rigid move the trajectory by
// exactly that transform.
TEST(TrajectoryAnchor, OneRigidMotionOfAllAnchorsMovesTheTrajectoryByIt) {
  const Isometry3d G = pose(3, -2, 0.3) * Isometry3d(Eigen::AngleAxisd(0.1, Vector3d::UnitX()));
  for (const Strategy strategy : {Strategy::elastic, Strategy::rigid}) {
    EstimatorStates states;
    states.update(keyframes(false));
    auto a = anchor(strategy);
    const auto planned = reference_in([](double) { return Isometry3d::Identity(); });
    a->set_trajectory(planned, states, {});
    std::vector<EstimatedState> moved = keyframes(false);
    for (auto& s : moved) s.T_WS = G * s.T_WS;
    states.update(moved);
    ASSERT_TRUE(a->update(states, ids_of(moved)));
    const auto& out = a->trajectory();
    ASSERT_EQ(out.size(), planned.size());
    const Eigen::Quaterniond q_G(G.linear());
    for (std::size_t j = 0; j < out.size(); ++j) {
      EXPECT_LT((out[j].position - G * planned[j].position).norm(), 1e-9);
      EXPECT_LT(out[j].orientation.angularDistance(q_G * planned[j].orientation), 1e-9);
      EXPECT_LT((out[j].velocity - G.linear() * planned[j].velocity).norm(), 1e-9);
      EXPECT_LT((out[j].acceleration - G.linear() * planned[j].acceleration).norm(), 1e-9);
      EXPECT_EQ(out[j].t, planned[j].t);
    }
  }
}

// A loop closure removes a drift that grew along the path: the elastic trajectory
// lands where the plan meant (beside the true path), the rigid one, moved by the
// newest state's correction only, does not.
TEST(TrajectoryAnchor, ElasticFollowsADriftThatGrowsAlongThePathRigidDoesNot) {
  double max_error[2] = {0, 0};
  int index = 0;
  for (const Strategy strategy : {Strategy::elastic, Strategy::rigid}) {
    EstimatorStates states;
    states.update(keyframes(true));
    auto a = anchor(strategy);
    a->set_trajectory(reference_in(drift), states, {});
    const auto corrected = keyframes(false);
    states.update(corrected);
    ASSERT_TRUE(a->update(states, ids_of(corrected)));
    const auto truth = reference_in([](double) { return Isometry3d::Identity(); });
    const auto& out = a->trajectory();
    max_error[index] = max_position_error(out, truth);
    // Continuity: consecutive states no farther apart than 1.5 × the planned 0.1 m.
    for (std::size_t j = 1; j < out.size(); ++j)
      EXPECT_LT((out[j].position - out[j - 1].position).norm(), 0.15);
    ++index;
  }
  RecordProperty("elastic_max_error_m", std::to_string(max_error[0]));
  RecordProperty("rigid_max_error_m", std::to_string(max_error[1]));
  EXPECT_LT(max_error[0], 0.06);  // measured 0.046 m: inverse-distance blending of anchors 1 m apart
  EXPECT_GT(max_error[1], 0.5);
}

// An estimator publishes each frame once and re-estimates only the states it keeps
// (keyframes; a VIO's window for a few frames): the frames the vehicle flew through
// last, never corrected, must not hold the elastic reference where the vehicle is.
// Measured while they were anchors: 2.97 m over the last 5 m, all of the correction.
TEST(TrajectoryAnchor, FramesTheEstimatorNoLongerCorrectsDoNotHoldTheReference) {
  EstimatorStates states;
  states.update(keyframes(true));
  for (int i = 1; i < 50; ++i) {  // frames every 0.1 m over the last 5 m, each published once
    const double x = 45 + 0.1 * i;
    if (i % 10 != 0) states.update({{static_cast<std::uint64_t>(1000 + i), drift(x) * pose(x, 0, 0), false}});
  }
  auto a = anchor(Strategy::elastic);
  a->set_trajectory(reference_in(drift), states, {});
  const auto corrected = keyframes(false);
  states.update(corrected);
  ASSERT_TRUE(a->update(states, ids_of(corrected)));
  const auto truth = reference_in([](double) { return Isometry3d::Identity(); });
  EXPECT_LT(max_position_error(a->trajectory(), truth, 450), 0.06);  // the last 5 m, where the frames are
}

// A second pass over the way out, 1.4 m off in the estimate before the loop closes: the
// trajectory was planned in the second pass's submaps (its K), so it moves with the
// second pass's keyframes when the loop closure corrects them, not with the first pass's
// that happen to lie near it in the drifted estimate. Measured with every keyframe as a
// candidate: 0.71 m off where the plan meant.
TEST(TrajectoryAnchor, ElasticFollowsTheKeyframesItWasPlannedIn) {
  const Vector3d offset(1.4, 0, 0);
  const auto drifted = [&](double) {
    Isometry3d D = Isometry3d::Identity();
    D.translation() = offset;
    return D;
  };
  std::vector<EstimatedState> first_pass = keyframes(false, 21), second_pass;
  std::vector<std::uint64_t> planned_in;
  for (int k = 0; k <= 20; ++k) {
    second_pass.push_back({static_cast<std::uint64_t>(100 + k), drifted(k) * pose(k, 0, 0), true});
    planned_in.push_back(100 + static_cast<std::uint64_t>(k));
  }
  double error[2] = {0, 0};
  for (const bool tied_to_plan : {true, false}) {
    EstimatorStates states;
    states.update(first_pass);
    states.update(second_pass);
    auto a = anchor(Strategy::elastic);
    std::vector<ReferenceState> planned = reference_in(drifted);
    planned.resize(201);  // x = 0 … 20 m
    a->set_trajectory(planned, states, tied_to_plan ? planned_in : std::vector<std::uint64_t>{});
    std::vector<EstimatedState> corrected = second_pass;
    for (int k = 0; k <= 20; ++k) corrected[static_cast<std::size_t>(k)].T_WS = pose(k, 0, 0);
    states.update(corrected);
    ASSERT_TRUE(a->update(states, ids_of(corrected)));
    const auto truth = reference_in([](double) { return Isometry3d::Identity(); });
    error[tied_to_plan ? 0 : 1] = max_position_error(a->trajectory(), truth);
  }
  RecordProperty("untied_max_error_m", std::to_string(error[1]));
  EXPECT_LT(error[0], 1e-9);
  EXPECT_GT(error[1], 0.3);
}

TEST(TrajectoryAnchor, NoneKeepsThePlan) {
  EstimatorStates states;
  states.update(keyframes(true));
  auto a = anchor(Strategy::none);
  const auto planned = reference_in(drift);
  a->set_trajectory(planned, states, {});
  const auto corrected = keyframes(false);
  states.update(corrected);
  EXPECT_FALSE(a->update(states, ids_of(corrected)));
  for (std::size_t j = 0; j < planned.size(); ++j)
    EXPECT_EQ(a->trajectory()[j].position, planned[j].position);
}

// Only changes of the states a trajectory is tied to deform it.
TEST(TrajectoryAnchor, UnrelatedUpdatesLeaveItAlone) {
  for (const Strategy strategy : {Strategy::elastic, Strategy::rigid}) {
    EstimatorStates states;
    states.update(keyframes(false, 10));
    auto a = anchor(strategy);
    a->set_trajectory(reference_in([](double) { return Isometry3d::Identity(); }), states, {});
    const std::vector<EstimatedState> later{{1000, pose(60, 0, 0), false}};
    states.update(later);
    EXPECT_FALSE(a->update(states, {1000}));
  }
}

TEST(TrajectoryAnchor, WithoutStatesTheTrajectoryPassesThrough) {
  const EstimatorStates empty;
  auto a = anchor(Strategy::elastic);
  const auto planned = reference_in([](double) { return Isometry3d::Identity(); });
  a->set_trajectory(planned, empty, {});
  EXPECT_EQ(a->trajectory().size(), planned.size());
  EXPECT_FALSE(a->update(empty, {1, 2}));
}

TEST(EstimatorStates, KeepsKeyframesOnly) {
  EstimatorStates states;
  states.update({{0, pose(0, 0, 0), true}});
  for (int x = 1; x <= 10; ++x) states.update({{static_cast<std::uint64_t>(x), pose(x, 0, 0), false}});
  states.update({{11, pose(11, 0, 0), true}, {12, pose(12, 0, 0), false}});
  states.update({{0, pose(0, 1, 0), false}});  // a keyframe re-estimated, sent without its flag
  EXPECT_EQ(states.candidates(), (std::vector<std::uint64_t>{0, 11}));
  EXPECT_EQ(states.pose(5), nullptr);
  ASSERT_NE(states.pose(0), nullptr);
  EXPECT_EQ(states.pose(0)->translation().y(), 1);
}

TEST(AnchorOptions, Validation) {
  AnchorOptions o;
  o.neighbours = 0;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("neighbours"), std::string::npos);
  EXPECT_THROW(make_anchor(o), std::invalid_argument);
}

}  // namespace
}  // namespace canopy::anchor
