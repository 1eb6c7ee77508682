// SlamBackend::merge, the contract of a background pose-graph solution merged into the
// realtime estimator (the figure-eight flight of slam_backend_test.cpp measures what
// the merges are worth): keyframes that left the window take the solution's poses, the
// window follows the correction of the graph's newest keyframe rigidly, every moved
// state is in the update; refused and superseded solutions move nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "canopy/estimator/slam/slam_backend.hpp"

namespace canopy::estimator::slam {
namespace {

Eigen::Isometry3d pose(double x, double y, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).matrix();
  T.translation() = Eigen::Vector3d(x, y, 1.5);
  return T;
}

vio::VioState keyframe(std::uint64_t id, bool is_keyframe = true) {
  vio::VioState s;
  s.id = id;
  s.stamp_ns = static_cast<std::int64_t>(id) * 100'000'000;
  s.T_WS = pose(0.5 * static_cast<double>(id), 0, 0);
  s.velocity_W = Eigen::Vector3d(5, 0, 0);
  s.keyframe = is_keyframe;
  return s;
}

vio::VioUpdate update_of(std::uint64_t first, std::uint64_t last) {
  vio::VioUpdate u;
  u.status = vio::TrackingStatus::kTracking;
  for (std::uint64_t id = first; id <= last; ++id) u.changed.push_back(keyframe(id));
  u.latest = u.changed.back();
  return u;
}

class Merge : public ::testing::Test {
 protected:
  Merge() : vio_(vio_options()), backend_({}, tiny_vocabulary(), camera(), Eigen::Isometry3d::Identity()) {
    // Keyframes 1–6 known; then 1–3 leave the window, 4–6 and a frame 7 are in it.
    vio::VioUpdate all = update_of(1, 6);
    backend_.process(vio_, all);
    window_ = update_of(4, 6);
    window_.changed.push_back(keyframe(7, false));
    window_.latest = window_.changed.back();
    backend_.process(vio_, window_);
    for (std::uint64_t id = 1; id <= 6; ++id) solve_.graph.nodes.push_back({id, keyframe(id).T_WS});
  }

  static vio::StereoCamera camera() { return {190, 190, 160, 120, 0.095, 320, 240}; }
  static vio::VioOptions vio_options() {
    vio::VioOptions o;
    o.camera = camera();
    return o;
  }
  static Vocabulary tiny_vocabulary() {
    std::vector<vio::Descriptor> descriptors(64);
    for (std::size_t i = 0; i < descriptors.size(); ++i)
      descriptors[i].fill(static_cast<std::uint8_t>(i * 4));
    return Vocabulary::train({descriptors}, {.branching = 2, .levels = 2});
  }

  vio::VisualInertialOdometry vio_;
  SlamBackend backend_;
  vio::VioUpdate window_;
  BackgroundSolve solve_;
};

TEST_F(Merge, PastKeyframesTakeTheSolutionAndTheWindowFollowsTheNewest) {
  PoseGraphSolution solution;
  solution.accepted = true;
  for (std::uint64_t id = 1; id <= 6; ++id)  // every keyframe moved 0.1 m per id sideways, turned 1°
    solution.T_WS.push_back(pose(0.5 * static_cast<double>(id), 0.1 * static_cast<double>(id), M_PI / 180));
  const MergeReport report = backend_.merge(solve_, solution, vio_, window_);
  ASSERT_TRUE(report.merged) << report.why_not;

  const Eigen::Isometry3d T_WnewW = solution.T_WS.back() * keyframe(6).T_WS.inverse();
  std::set<std::uint64_t> reported;
  for (const vio::VioState& s : window_.changed) {
    reported.insert(s.id);
    const Eigen::Isometry3d expected = s.id <= 3 ? solution.T_WS[s.id - 1] : T_WnewW * keyframe(s.id).T_WS;
    EXPECT_TRUE(s.T_WS.isApprox(expected, 1e-9)) << "state " << s.id;
    // Velocities turn with their states.
    EXPECT_NEAR(std::atan2(s.velocity_W.y(), s.velocity_W.x()), M_PI / 180, 1e-9) << "state " << s.id;
  }
  EXPECT_EQ(reported, (std::set<std::uint64_t>{1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(report.moved, 7u);
  EXPECT_TRUE(window_.latest.T_WS.isApprox(T_WnewW * keyframe(7).T_WS, 1e-9));
  EXPECT_NEAR(report.newest_turned_deg, 1.0, 1e-9);
}

TEST_F(Merge, KeyframesTheSolutionLeftInPlaceAreNotReported) {
  PoseGraphSolution solution;
  solution.accepted = true;
  for (const PoseGraphNode& n : solve_.graph.nodes) solution.T_WS.push_back(n.T_WS);
  const MergeReport report = backend_.merge(solve_, solution, vio_, window_);
  ASSERT_TRUE(report.merged);
  EXPECT_EQ(window_.changed.size(), 4u);  // the window's own states only
  EXPECT_NEAR(report.newest_moved_m, 0, 1e-12);
}

TEST_F(Merge, ARefusedSolutionMovesNothing) {
  PoseGraphSolution solution;
  solution.refusal = "the loop from keyframe 6 to 1 does not fit the graph";
  const MergeReport report = backend_.merge(solve_, solution, vio_, window_);
  EXPECT_FALSE(report.merged);
  EXPECT_EQ(report.why_not, solution.refusal);
  EXPECT_EQ(window_.changed.size(), 4u);
  EXPECT_TRUE(window_.latest.T_WS.isApprox(keyframe(7).T_WS));
}

TEST_F(Merge, AGraphTakenBeforeALaterLoopIsSuperseded) {
  solve_.loops = 1;  // the backend has none: a loop accepted since would differ the same way
  PoseGraphSolution solution;
  solution.accepted = true;
  for (const PoseGraphNode& n : solve_.graph.nodes) solution.T_WS.push_back(n.T_WS * pose(0, 1, 0));
  const MergeReport report = backend_.merge(solve_, solution, vio_, window_);
  EXPECT_FALSE(report.merged);
  EXPECT_NE(report.why_not.find("superseded"), std::string::npos) << report.why_not;
  EXPECT_EQ(window_.changed.size(), 4u);
}

TEST_F(Merge, NoLoopNoGraph) { EXPECT_FALSE(backend_.take_pose_graph().has_value()); }

}  // namespace
}  // namespace canopy::estimator::slam
