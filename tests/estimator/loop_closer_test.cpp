// Loop closing on the simulated figure-eight with the default vocabulary: keyframes every
// 0.5 m over three laps, their poses from a drifting odometry (1 % scale, 0.1°/m of
// heading), handed to the LoopCloser as an estimator would, corrections carried on into
// the following keyframes. Checked against the ground truth: every accepted loop is a true
// place (its verified relative pose agrees with the truth), enough revisits verify, a
// loop comes within the first 10 m of the second and of the third lap, and the corrected
// keyframes are closer to the truth than the drifting ones; a straight flight, which
// revisits nothing, closes none.
#include "canopy/estimator/slam/loop_closer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "canopy/estimator/vio/so3.hpp"
#include "simulated_sequence.hpp"

namespace canopy::estimator::slam {
namespace {

struct TrueKeyframe {
  double t = 0;
  Eigen::Isometry3d T_WS = Eigen::Isometry3d::Identity();
  std::vector<vio::Keypoint> keypoints;
};

// A keyframe every 0.5 m of the camera's path, with its stereo keypoints.
std::vector<TrueKeyframe> keyframes_of(const vio::test::SimulatedSequence& sequence) {
  const auto& options = sequence.options();
  const vio::StereoFrontend frontend({}, sequence.camera());
  std::vector<TrueKeyframe> keyframes;
  Eigen::Vector3d last = Eigen::Vector3d::Constant(1e9);
  for (std::size_t f = 0; f < sequence.frame_stamps().size(); ++f) {
    const double t = sequence.frame_stamps()[f] * 1e-9;
    const Eigen::Isometry3d T_WS = sequence.T_WS(t);
    if (((T_WS * sequence.T_SC()).translation() - last).norm() < 0.5) continue;
    last = (T_WS * sequence.T_SC()).translation();
    const auto images = sequence.render(f);
    const vio::GrayImage left{options.width, options.height, options.width, images.left.data()};
    const vio::GrayImage right{options.width, options.height, options.width, images.right.data()};
    keyframes.push_back({t, T_WS, frontend.detect(left, right).keypoints});
  }
  return keyframes;
}

class FigureEight : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sequence_ =
        new vio::test::SimulatedSequence(vio::test::mission_camera_options(140));  // three laps and a bit
    *keyframes_ = keyframes_of(*sequence_);
  }
  static void TearDownTestSuite() {
    delete sequence_;
    keyframes_->clear();
  }

  Eigen::Isometry3d T_WC(const Eigen::Isometry3d& T_WS) const { return T_WS * sequence_->T_SC(); }

  // An older keyframe whose camera centre is within 1.5 m and optical axis within 20°
  // (issue 18's revisit), at least `min_age_s` older.
  bool revisits(std::size_t k, std::size_t old, double min_age_s) const {
    const auto& a = (*keyframes_)[k];
    const auto& b = (*keyframes_)[old];
    const Eigen::Isometry3d ca = T_WC(a.T_WS), cb = T_WC(b.T_WS);
    return b.t <= a.t - min_age_s && (ca.translation() - cb.translation()).norm() < 1.5 &&
           std::acos(std::clamp(ca.linear().col(2).dot(cb.linear().col(2)), -1.0, 1.0)) < 20 * M_PI / 180;
  }

  static vio::test::SimulatedSequence* sequence_;
  static std::vector<TrueKeyframe>* keyframes_;
};

vio::test::SimulatedSequence* FigureEight::sequence_ = nullptr;
std::vector<TrueKeyframe>* FigureEight::keyframes_ = new std::vector<TrueKeyframe>;

// The truth's step from one keyframe to the next, as a drifting odometry measures it.
Eigen::Isometry3d drifted_step(const Eigen::Isometry3d& truth_step) {
  Eigen::Isometry3d step = truth_step;
  const double length = truth_step.translation().norm();
  step.translation() *= 1.01;
  step.linear() = step.linear() * Eigen::AngleAxisd(0.1 * M_PI / 180 * length, Eigen::Vector3d::UnitZ());
  return step;
}

double rms_position_error(const std::vector<Eigen::Isometry3d>& poses,
                          const std::vector<TrueKeyframe>& truth) {
  double sum = 0;
  for (std::size_t k = 0; k < poses.size(); ++k)
    sum += (poses[k].translation() - truth[k].T_WS.translation()).squaredNorm();
  return std::sqrt(sum / static_cast<double>(poses.size()));
}

TEST_F(FigureEight, ClosesOnlyTrueLoopsAndTakesTheDriftOut) {
  const auto& truth = *keyframes_;
  ASSERT_GT(truth.size(), 300U);
  const LoopCloserOptions options;
  LoopCloser closer(options, Vocabulary::load(CANOPY_DEFAULT_VOCABULARY), sequence_->camera(),
                    sequence_->T_SC());
  std::vector<Eigen::Isometry3d> drifting{truth.front().T_WS};
  Eigen::Isometry3d estimate = truth.front().T_WS;
  int loops = 0, false_loops = 0, revisit_count = 0, verified_revisits = 0;
  // A lap begins where a keyframe revisits the first keyframe (the start) again; the
  // keyframes near the start in one pass count once.
  constexpr double kOnePassS = 20;
  std::vector<double> lap_start_m, lap_start_t, loop_m;
  double travelled_m = 0, worst_m = 0, worst_deg = 0;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    if (k > 0) {
      const Eigen::Isometry3d step = drifted_step(truth[k - 1].T_WS.inverse() * truth[k].T_WS);
      estimate = estimate * step;
      drifting.push_back(drifting.back() * step);
      travelled_m += step.translation().norm();
    }
    bool revisit = false;
    for (std::size_t old = 0; old < k && !revisit; ++old) revisit = revisits(k, old, options.min_age_s);
    if (revisits(k, 0, options.min_age_s) &&
        (lap_start_t.empty() || truth[k].t > lap_start_t.back() + kOnePassS)) {
      lap_start_m.push_back(travelled_m);
      lap_start_t.push_back(truth[k].t);
    }
    revisit_count += revisit;
    const auto closure = closer.add_keyframe({k, truth[k].t, estimate, truth[k].keypoints});
    if (closer.last_verified_place()) verified_revisits += revisit;
    if (!closure) continue;
    ASSERT_TRUE(closure->accepted()) << closure->correction.refusal;
    ++loops;
    loop_m.push_back(travelled_m);
    // A true loop: the verified relative pose is the true one.
    const Eigen::Isometry3d true_relative =
        T_WC(truth[closure->revisited].T_WS).inverse() * T_WC(truth[closure->current].T_WS);
    const Eigen::Isometry3d error = true_relative.inverse() * closure->verification.T_ColdCnew;
    const double error_deg = Eigen::AngleAxisd(error.linear()).angle() * 180 / M_PI;
    // Wrong place, not an imprecise pose: the largest errors of true loops are
    // 7 cm and 1.3° (26 inliers of a 320 x 240 frame).
    if (error.translation().norm() > 0.3 || error_deg > 3.0) ++false_loops;
    worst_m = std::max(worst_m, error.translation().norm());
    worst_deg = std::max(worst_deg, error_deg);
    // The closer moved the current keyframe: the odometry goes on from there.
    estimate = *closer.pose(k);
  }
  std::vector<Eigen::Isometry3d> corrected;
  for (std::size_t k = 0; k < truth.size(); ++k) corrected.push_back(*closer.pose(k));
  const double ate_drifting = rms_position_error(drifting, truth);
  const double ate_corrected = rms_position_error(corrected, truth);
  const LoopCloserCounters& c = closer.counters();
  std::cout << truth.size() << " keyframes, " << revisit_count << " revisits, " << verified_revisits
            << " verified; " << c.candidates << " candidates, " << c.verified << " verified, " << loops
            << " loops (" << false_loops << " false, largest error " << worst_m << " m, " << worst_deg
            << " deg, " << c.refused_by_budget << " refused); ATE drifting " << ate_drifting
            << " m, corrected " << ate_corrected << " m\n";
  // Laps 2 and 3 (the sequence ends early in a fourth): where each begins and its first loop.
  ASSERT_GE(lap_start_m.size(), 2U);
  for (std::size_t lap = 0; lap < 2; ++lap) {
    const auto first = std::lower_bound(loop_m.begin(), loop_m.end(), lap_start_m[lap]);
    ASSERT_NE(first, loop_m.end()) << "lap " << lap + 2 << " closes no loop";
    std::cout << "lap " << lap + 2 << " begins at " << lap_start_m[lap] << " m, its first loop at " << *first
              << " m\n";
    EXPECT_LT(*first, lap_start_m[lap] + 10) << "lap " << lap + 2;
  }
  EXPECT_EQ(false_loops, 0);
  ASSERT_GE(revisit_count, 50);
  EXPECT_GE(verified_revisits, 0.3 * revisit_count);
  EXPECT_LT(ate_corrected, 0.6 * ate_drifting);
}

}  // namespace
}  // namespace canopy::estimator::slam

namespace canopy::estimator::slam {
namespace {

// The forest's repeated texture is the classic source of false loops: the keyframes of
// another forest along the same path (old enough and where the estimate allows) score as
// places, and none may be accepted.
TEST_F(FigureEight, AnotherForestAlongTheSamePathClosesNoLoop) {
  // Forest 2's first lap up to where it would revisit its own start.
  const vio::test::SimulatedSequence other(vio::test::mission_camera_options(40, 2));
  const auto others = keyframes_of(other);
  LoopCloser closer({}, Vocabulary::load(CANOPY_DEFAULT_VOCABULARY), sequence_->camera(), sequence_->T_SC());
  const double lap_s = 40;  // forest 1's first lap, before it revisits anything
  std::size_t first_lap = 0;
  for (; (*keyframes_)[first_lap].t < lap_s; ++first_lap) {
    const TrueKeyframe& k = (*keyframes_)[first_lap];
    ASSERT_FALSE(closer.add_keyframe({first_lap, k.t, k.T_WS, k.keypoints}));
  }
  const LoopCloserCounters before = closer.counters();
  int loops = 0;
  for (std::size_t k = 0; k < others.size(); ++k)
    loops +=
        closer.add_keyframe({first_lap + k, 2 * lap_s + others[k].t, others[k].T_WS, others[k].keypoints})
            .has_value();
  const LoopCloserCounters& c = closer.counters();
  std::cout << first_lap << " keyframes of forest 1, " << others.size()
            << " of forest 2: " << c.candidates - before.candidates << " candidates passed the score, "
            << c.verified - before.verified << " verified, " << loops << " loops\n";
  EXPECT_GT(c.candidates - before.candidates, 0U);  // the query was put to the test
  EXPECT_EQ(loops, 0);
}

}  // namespace
}  // namespace canopy::estimator::slam

namespace canopy::estimator::slam {
namespace {

// A loop whose error the drift budget cannot explain (the second lap's estimate put 1 m
// and 10° off, against a budget of 0.5 % and 0.05°/m) is not looked for: no place of the
// first lap verifies from the second, and every keyframe of the first lap keeps its pose
// bit-identical (the second lap may close loops on itself: it is off as a whole). With
// the default budget (5 %, 0.2°/m) the same offset is drift a loop takes out.
TEST_F(FigureEight, ALoopBeyondTheDriftBudgetIsNotClosedAndMovesNothing) {
  Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();
  offset.linear() = Eigen::AngleAxisd(10 * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  offset.translation() = Eigen::Vector3d(1, 0, 0);
  constexpr double kLap2BeginsS = 40;
  for (const bool tight : {true, false}) {
    LoopCloserOptions options;
    if (tight)
      options.correction.max_drift_fraction = 0.005, options.correction.max_rotation_deg_per_m = 0.05;
    LoopCloser closer(options, Vocabulary::load(CANOPY_DEFAULT_VOCABULARY), sequence_->camera(),
                      sequence_->T_SC());
    std::vector<Eigen::Isometry3d> given;
    std::vector<LoopClosure> to_lap_1;
    // Lap 2, until it would revisit itself (lap 3 begins at about 80 s).
    for (std::size_t k = 0; (*keyframes_)[k].t < 75; ++k) {
      const TrueKeyframe& keyframe = (*keyframes_)[k];
      given.push_back(keyframe.t < kLap2BeginsS ? keyframe.T_WS : offset * keyframe.T_WS);
      const auto closure = closer.add_keyframe({k, keyframe.t, given.back(), keyframe.keypoints});
      if (closure && closure->revisited_t_s < kLap2BeginsS) to_lap_1.push_back(*closure);
    }
    if (!tight) {
      ASSERT_FALSE(to_lap_1.empty());
      EXPECT_TRUE(to_lap_1.front().accepted()) << to_lap_1.front().correction.refusal;
      EXPECT_GT(to_lap_1.front().correction.position_error_m, 0.5);
      continue;
    }
    EXPECT_TRUE(to_lap_1.empty());
    for (std::size_t k = 0; (*keyframes_)[k].t < kLap2BeginsS; ++k)
      EXPECT_TRUE(closer.pose(k)->matrix() == given[k].matrix()) << "keyframe " << k << " moved";
    EXPECT_THROW(closer.add_keyframe({0, 100, Eigen::Isometry3d::Identity(), {}}), std::invalid_argument);
  }
}

}  // namespace
}  // namespace canopy::estimator::slam

namespace canopy::estimator::slam {
namespace {

// A straight 200 m flight never sees a place twice: it closes no loop. With the default
// spatial gate no old keyframe is near enough to be a candidate; with the gate opened
// (view_distance_m 100 m, every keyframe old enough is in reach) the candidates that the
// forest's repeated texture scores as places go to verification, and none verifies.
TEST(StraightFlight, TwoHundredMetresCloseNoLoopEvenWithTheSpatialGateOpen) {
  vio::test::SequenceOptions options = vio::test::mission_camera_options(84);
  options.path = vio::test::SequencePath::straight;
  const vio::test::SimulatedSequence sequence(options);
  const auto keyframes = keyframes_of(sequence);
  ASSERT_GT(sequence.distance_m(0, options.duration_s), 200);
  for (const bool gate_open : {false, true}) {
    LoopCloserOptions closer_options;
    if (gate_open) closer_options.view_distance_m = 100;
    LoopCloser closer(closer_options, Vocabulary::load(CANOPY_DEFAULT_VOCABULARY), sequence.camera(),
                      sequence.T_SC());
    Eigen::Isometry3d estimate = keyframes.front().T_WS;
    int loops = 0;
    for (std::size_t k = 0; k < keyframes.size(); ++k) {
      if (k > 0) estimate = estimate * drifted_step(keyframes[k - 1].T_WS.inverse() * keyframes[k].T_WS);
      loops += closer.add_keyframe({k, keyframes[k].t, estimate, keyframes[k].keypoints}).has_value();
    }
    const LoopCloserCounters& c = closer.counters();
    std::cout << keyframes.size() << " keyframes, view distance " << closer_options.view_distance_m
              << " m: " << c.candidates << " candidates, " << c.verifications << " verifications, "
              << c.verified << " verified, " << loops << " loops\n";
    EXPECT_EQ(loops, 0);
    EXPECT_EQ(c.verified, 0U);
    if (gate_open) {
      EXPECT_GT(c.verifications, 0U);  // the gate open, verification decides
    }
  }
}

}  // namespace
}  // namespace canopy::estimator::slam

namespace canopy::estimator::slam {
namespace {

// The way back of an out-and-back flight passes the places of the way out 5 m to the side
// and sees their trunks from the far side: the forest's texture, not its geometry. With
// the default view gate no keyframe of the way out is a candidate; opened to 180 degrees,
// the way out's keyframes pass the place score and go to verification.
TEST(OutAndBackFlight, TheFarSideOfAPlaceIsNoCandidate) {
  vio::test::SequenceOptions options = vio::test::mission_camera_options(46);
  options.path = vio::test::SequencePath::out_and_back;
  const vio::test::SimulatedSequence sequence(options);
  const auto keyframes = keyframes_of(sequence);
  for (const bool gate_open : {false, true}) {
    LoopCloserOptions closer_options;
    if (gate_open) closer_options.max_view_angle_deg = 180;
    LoopCloser closer(closer_options, Vocabulary::load(CANOPY_DEFAULT_VOCABULARY), sequence.camera(),
                      sequence.T_SC());
    int loops = 0;
    for (std::size_t k = 0; k < keyframes.size(); ++k)
      loops +=
          closer.add_keyframe({k, keyframes[k].t, keyframes[k].T_WS, keyframes[k].keypoints}).has_value();
    const LoopCloserCounters& c = closer.counters();
    std::cout << keyframes.size() << " keyframes, view angle up to " << closer_options.max_view_angle_deg
              << " deg: " << c.candidates << " candidates, " << c.verified << " verified, " << loops
              << " loops\n";
    if (gate_open) {
      EXPECT_GT(c.candidates, 0U);
    } else {
      EXPECT_EQ(c.candidates, 0U);
      EXPECT_EQ(loops, 0);
    }
  }
}

}  // namespace
}  // namespace canopy::estimator::slam
