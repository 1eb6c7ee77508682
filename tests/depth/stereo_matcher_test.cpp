#include "canopy/depth/stereo_matcher.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <random>

#include "canopy/depth/disparity_metrics.hpp"
#include "canopy/sim/forest.hpp"
#include "canopy/sim/stereo_camera.hpp"
#include "canopy/sim/world.hpp"
#include "test_support.hpp"

namespace canopy::depth {
namespace {

const std::filesystem::path kCones =
    std::filesystem::path(CANOPY_SOURCE_DIR) / "../shared/data/stereo/middlebury2003";

// One metric from the evaluator's JSON line.
double metric(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\":");
  if (at == std::string::npos) return std::numeric_limits<double>::quiet_NaN();
  return std::stod(json.substr(at + key.size() + 3));
}

test::ProcessResult evaluate(const std::string& left, const std::string& right,
                             std::vector<std::string> sets) {
  std::vector<std::string> args{"--left",      (kCones / left).string(),
                                "--right",     (kCones / right).string(),
                                "--gt",        (kCones / "cones_disp_02.png").string(),
                                "--gt-scale",  "4",
                                "--border",    "10",
                                "--occlusion", (kCones / "cones_occlusion.png").string()};
  for (const auto& s : sets) {
    args.push_back("--set");
    args.push_back(s);
  }
  return test::run_program(CANOPY_DEPTH_EVAL, args, {});
}

// OpenCV's regression data for StereoSGBM on Cones (its parameters: 64 disparities,
// block 5, P1 = 10·b², P2 = 40·b², 5-direction SGBM, colour images): 0.2253 bad pixels
// overall, 0.1415 non-occluded. Our evaluation reproduces them — sub-pixel rather
// than OpenCV's rounded disparities makes the small difference.
TEST(ConesEvaluation, ReproducesOpenCvsPublishedBadPixels) {
  if (!std::filesystem::exists(kCones / "cones_image_02.png"))
    GTEST_SKIP() << "reference data not found: " << kCones << " (../shared/data)";
  const auto r =
      evaluate("cones_image_02.png", "cones_image_06.png",
               {"mode=sgbm", "block_size=5", "num_disparities=64", "p1=250", "p2=1000", "disp12_max_diff=1",
                "pre_filter_cap=63", "uniqueness_ratio=10", "speckle_window=100", "speckle_range=32"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NEAR(metric(r.out, "bad_1px_nonocc"), 0.1415, 0.01) << r.out;
  EXPECT_NEAR(metric(r.out, "bad_1px"), 0.2253, 0.01) << r.out;
}

// depth.sgbm's defaults (3-way, OpenCV's recommended penalties) on the grey pair do
// better than the published figure.
TEST(ConesEvaluation, ComponentDefaultsDoBetter) {
  if (!std::filesystem::exists(kCones / "cones_left_gray.tif"))
    GTEST_SKIP() << "reference data not found: " << kCones << " (../shared/data)";
  const auto r = evaluate("cones_left_gray.tif", "cones_right_gray.tif", {});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_LT(metric(r.out, "bad_1px_nonocc"), 0.1415) << r.out;
  EXPECT_GT(metric(r.out, "density"), 0.8) << r.out;
}

TEST(ConesEvaluation, BadArgumentsAreClearErrors) {
  const auto missing = test::run_program(CANOPY_DEPTH_EVAL, {"--left", "/nonexistent.png"}, {});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("cannot read left image '/nonexistent.png'"), std::string::npos) << missing.err;
  const auto unknown = test::run_program(CANOPY_DEPTH_EVAL, {"--set", "blocksize=3"}, {});
  EXPECT_NE(unknown.err.find("unknown parameter 'blocksize' (known: "), std::string::npos) << unknown.err;
}

ImageView8 view(const std::vector<std::uint8_t>& pixels, int width, int height) {
  return {width, height, 1, static_cast<std::size_t>(width), pixels.data()};
}

// Simulator frames: depth within 6.5 m against the rendered ground truth.
TEST(StereoMatcher, DepthOfSimulatedForestFrames) {
  sim::ForestOptions fo;
  fo.size_m = 40;
  fo.trees_per_hectare = 1000;
  fo.min_spacing_m = 1.5;
  fo.clear_radius_m = 1.0;
  const sim::World world(sim::generate_forest(fo));
  const sim::StereoRig rig;
  StereoMatcher matcher({});
  double abs_sum = 0;
  std::size_t valid = 0, in_range = 0;
  for (int view_index = 0; view_index < 4; ++view_index) {
    Eigen::Isometry3d T_WS = Eigen::Isometry3d::Identity();
    T_WS.translation() = Eigen::Vector3d(0, 0, 1.5);
    T_WS.linear() = Eigen::AngleAxisd(1.57 * view_index, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const auto images = sim::render_stereo(world, rig, T_WS, {}, view_index);
    const int w = rig.camera.width, h = rig.camera.height;
    const auto depth =
        depth_from_disparity(matcher.disparity(view(images.left, w, h), view(images.right, w, h)),
                             rig.camera.fx, rig.baseline_m, 6.5);
    for (std::size_t i = 0; i < depth.size(); ++i) {
      const float truth = images.depth[i];
      if (!(truth < 6.5)) continue;
      ++in_range;
      if (!std::isfinite(depth[i])) continue;
      ++valid;
      abs_sum += std::abs(depth[i] - truth);
    }
  }
  ASSERT_GT(in_range, 100000u);
  const double mae = abs_sum / valid, density = static_cast<double>(valid) / in_range;
  RecordProperty("mae_m", std::to_string(mae));
  RecordProperty("density", std::to_string(density));
  EXPECT_LT(mae, 0.3);  // the paper's CNN: 0.63 m
  EXPECT_GT(density, 0.7);
}

TEST(StereoMatcher, TexturelessImagesGiveNoDepthNotGarbage) {
  const std::vector<std::uint8_t> flat(320 * 240, 128);
  StereoMatcher matcher({});
  const auto z =
      depth_from_disparity(matcher.disparity(view(flat, 320, 240), view(flat, 320, 240)), 190, 0.1, 6.5);
  std::size_t in_range = 0;
  for (const float x : z) in_range += x < 6.5F;  // NaN and +Inf are not
  EXPECT_LT(in_range, z.size() / 20);
}

TEST(StereoMatcher, RejectsMismatchedImagesAndBadOptions) {
  const std::vector<std::uint8_t> a(320 * 240, 1), b(160 * 120, 1);
  StereoMatcher matcher({});
  EXPECT_THROW(matcher.disparity(view(a, 320, 240), view(b, 160, 120)), std::invalid_argument);
  EXPECT_THROW(matcher.disparity({}, {}), std::invalid_argument);
  SgbmOptions o;
  o.num_disparities = 60;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("multiple of 16"), std::string::npos);
  EXPECT_THROW(StereoMatcher{o}, std::invalid_argument);
  o = {};
  o.mode = "fast";
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("sgbm, hh, 3way, hh4"), std::string::npos);
}

TEST(DepthFromDisparity, FollowsRep117) {
  const auto z = depth_from_disparity({38.0F, 0.0F, NAN, -1.0F, 2.0F}, 380, 0.1, 6.5);
  EXPECT_FLOAT_EQ(z[0], 1.0F);
  EXPECT_TRUE(std::isnan(z[1]));
  EXPECT_TRUE(std::isnan(z[2]));
  EXPECT_TRUE(std::isnan(z[3]));
  EXPECT_EQ(z[4], INFINITY);  // 19 m: beyond range
}

TEST(EvaluateDisparity, CountsBadPixelsOnKnownTruth) {
  // 4 × 1: truth 10, 10, 10, unknown; estimate exact, 1.5 off, invalid, anything.
  const auto m = evaluate_disparity({10.0F, 11.5F, NAN, 3.0F}, {10, 10, 10, 0}, 4, 1, {1, 1, 0, 1}, 0);
  EXPECT_EQ(m.pixels, 3u);
  EXPECT_DOUBLE_EQ(m.bad_1px, 2.0 / 3);
  EXPECT_DOUBLE_EQ(m.bad_2px, 1.0 / 3);
  EXPECT_DOUBLE_EQ(m.bad_1px_nonocc, 1.0 / 2);
  EXPECT_DOUBLE_EQ(m.mae_px, 0.75);
  EXPECT_DOUBLE_EQ(m.density, 2.0 / 3);
  EXPECT_THROW(evaluate_disparity({1}, {1, 2}, 2, 1, {}, 0), std::invalid_argument);
}

}  // namespace
}  // namespace canopy::depth
