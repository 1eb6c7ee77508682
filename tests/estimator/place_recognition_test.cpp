// Place recognition on the simulated figure-eight with the default vocabulary (detection
// only, no verification): keyframes every 0.5 m over two laps; a keyframe of the second
// lap revisits an older one whose camera centre is within 1.5 m and whose optical axis is
// within 20° (issue 18's definition); the database holds the keyframes older than 20 s.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "canopy/estimator/slam/keyframe_database.hpp"
#include "simulated_sequence.hpp"
#include "training_views.hpp"

namespace canopy::estimator::slam {
namespace {

struct Keyframe {
  std::uint64_t id;
  double t;
  Eigen::Vector3d centre, axis;  // camera 1 in W
  BowVector bow;
};

TEST(PlaceRecognition, FindsTheRevisitedKeyframeInTheTopFiveOnTheFigureEight) {
  const auto options = vio::test::mission_camera_options(95);  // two laps and a bit
  const vio::test::SimulatedSequence sequence(options);
  const Vocabulary vocabulary = Vocabulary::load(CANOPY_DEFAULT_VOCABULARY);
  const vio::StereoFrontend frontend({}, sequence.camera());
  std::vector<Keyframe> keyframes;
  Eigen::Vector3d last = Eigen::Vector3d::Constant(1e9);
  for (std::size_t f = 0; f < sequence.frame_stamps().size(); ++f) {
    const double t = sequence.frame_stamps()[f] * 1e-9;
    const Eigen::Isometry3d T_WC = sequence.T_WS(t) * sequence.T_SC();
    if ((T_WC.translation() - last).norm() < 0.5) continue;
    last = T_WC.translation();
    const auto images = sequence.render(f);
    const auto descriptors =
        vocab::descriptors_of(frontend, {options.width, options.height, options.width, images.left.data()});
    keyframes.push_back(
        {keyframes.size(), t, T_WC.translation(), T_WC.linear().col(2), vocabulary.transform(descriptors)});
  }
  KeyframeDatabase db;
  std::size_t added = 0;
  int revisits = 0, in_top_5 = 0, first = 0;
  for (const Keyframe& k : keyframes) {
    while (added < keyframes.size() && keyframes[added].t < k.t - 20) {
      db.add(keyframes[added].id, keyframes[added].bow);
      ++added;
    }
    auto revisited = [&](const Keyframe& old) {
      return old.t < k.t - 20 && (old.centre - k.centre).norm() < 1.5 &&
             std::acos(std::clamp(old.axis.dot(k.axis), -1.0, 1.0)) < 20 * M_PI / 180;
    };
    if (std::none_of(keyframes.begin(), keyframes.end(), revisited)) continue;
    ++revisits;
    const auto top = db.query(k.bow, 5);
    in_top_5 += std::any_of(top.begin(), top.end(),
                            [&](const PlaceCandidate& c) { return revisited(keyframes[c.keyframe]); });
    first += !top.empty() && revisited(keyframes[top.front().keyframe]);
  }
  std::cout << keyframes.size() << " keyframes, " << revisits << " revisits, a revisited keyframe first for "
            << first << ", in the top 5 for " << in_top_5 << "\n";
  ASSERT_GE(revisits, 50);
  EXPECT_GE(in_top_5, 0.6 * revisits);
}

}  // namespace
}  // namespace canopy::estimator::slam
