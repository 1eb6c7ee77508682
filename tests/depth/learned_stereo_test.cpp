#include "canopy/depth/learned_stereo.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>

#include "test_support.hpp"

namespace canopy::depth {
namespace {

// A tiny model from tests/depth/make_onnx_model.py: out = a·left + b·right, `channels` maps.
std::string make_model(const test::TempDir& dir, const std::string& name, int width, int height, double a,
                       double b, int channels = 1) {
  const std::string path = (dir.path() / name).string();
  const std::string command = "/usr/bin/python3 " CANOPY_SOURCE_DIR "/tests/depth/make_onnx_model.py " +
                              path + " " + std::to_string(width) + " " + std::to_string(height) + " " +
                              std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(channels);
  EXPECT_EQ(std::system(command.c_str()), 0) << "needs Debian's python3-onnx (tools/setup): " << command;
  return path;
}

LearnedStereoOptions options_for(const std::string& model) {
  LearnedStereoOptions o;
  o.model_path = model;
  o.input_width = 32;
  o.input_height = 24;
  return o;
}

ImageView8 view(const std::vector<std::uint8_t>& pixels, int width, int height) {
  return {width, height, 1, static_cast<std::size_t>(width), pixels.data()};
}

// left = 51 → 51/255 = 0.2 → ×100 = 20 px at the network's 32 px width → 40 px at 64 px.
TEST(LearnedStereo, PreAndPostProcessingAsDocumented) {
  test::TempDir dir;
  LearnedStereo net(options_for(make_model(dir, "m.onnx", 32, 24, 100, 0)));
  const std::vector<std::uint8_t> left(64 * 48, 51), right(64 * 48, 200);
  const auto d = net.infer(view(left, 64, 48), view(right, 64, 48));
  ASSERT_EQ(d.size(), 64u * 48u);
  for (const float x : d) ASSERT_NEAR(x, 40.0F, 1e-3F);
  // Normalisation: (0.2 − 0.1) / 0.5 = 0.2 → the same 40 px; the right channel enters with weight b.
  LearnedStereoOptions o = options_for(make_model(dir, "n.onnx", 32, 24, 100, 10));
  o.mean = 0.1;
  o.stddev = 0.5;
  LearnedStereo normalised(o);
  const float expected = static_cast<float>((100 * (0.2 - 0.1) / 0.5 + 10 * (200 / 255.0 - 0.1) / 0.5) * 2);
  EXPECT_NEAR(normalised.infer(view(left, 64, 48), view(right, 64, 48))[0], expected, 1e-2F);
}

TEST(LearnedStereo, DepthOutputIsOnlyScaled) {
  test::TempDir dir;
  LearnedStereoOptions o = options_for(make_model(dir, "m.onnx", 32, 24, 10, 0));
  o.output = "depth";
  o.output_scale = 0.5;
  LearnedStereo net(o);
  const std::vector<std::uint8_t> left(64 * 48, 255);
  EXPECT_NEAR(net.infer(view(left, 64, 48), view(left, 64, 48))[100], 5.0F, 1e-4F);  // 1.0 × 10 × 0.5
}

TEST(LearnedStereo, NonPositiveOutputIsInvalid) {
  test::TempDir dir;
  LearnedStereo net(options_for(make_model(dir, "m.onnx", 32, 24, 100, 0)));
  const std::vector<std::uint8_t> black(32 * 24, 0);
  for (const float x : net.infer(view(black, 32, 24), view(black, 32, 24))) ASSERT_TRUE(std::isnan(x));
}

TEST(LearnedStereo, BadModelsAreClearErrorsWhenLoading) {
  test::TempDir dir;
  auto message = [](const LearnedStereoOptions& o) {
    try {
      LearnedStereo net(o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(options_for((dir.path() / "missing.onnx").string())).find("does not exist"),
            std::string::npos);
  const std::string garbage = dir.write("garbage.onnx", "not a model");
  EXPECT_NE(message(options_for(garbage)).find("cannot be read"), std::string::npos);
  const std::string three = make_model(dir, "three.onnx", 32, 24, 1, 0, 3);
  EXPECT_NE(message(options_for(three)).find("returns shape [1, 3, 24, 32], expected [1, 1, 24, 32]"),
            std::string::npos)
      << message(options_for(three));
  EXPECT_NE(message(options_for("")).find("model_path is empty"), std::string::npos);
}

TEST(LearnedStereo, RejectsMismatchedImages) {
  test::TempDir dir;
  LearnedStereo net(options_for(make_model(dir, "m.onnx", 32, 24, 1, 0)));
  const std::vector<std::uint8_t> a(64 * 48, 1), b(32 * 24, 1);
  EXPECT_THROW(net.infer(view(a, 64, 48), view(b, 32, 24)), std::invalid_argument);
}

}  // namespace
}  // namespace canopy::depth
