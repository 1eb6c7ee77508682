// The EuRoC reader and rectification on the real V1_01 slice, and its errors on broken
// folders.
#include "canopy/dataset/euroc.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "canopy/estimator/vio/stereo_frontend.hpp"
#include "test_support.hpp"

namespace canopy::dataset {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const fs::path kSlice = test::euroc_slice();

#define SKIP_WITHOUT_SLICE()                                                       \
  if (!fs::exists(kSlice / "mav0")) {                                              \
    GTEST_SKIP() << "reference data not found: " << kSlice << " (../shared/data)"; \
  }

TEST(EurocDataset, ReadsTheSlice) {
  SKIP_WITHOUT_SLICE();
  const auto seq =
      read_euroc((kSlice / "mav0").string(), (kSlice / "gt_V1_01_easy_vicon2gt_openvins.csv").string());
  EXPECT_EQ(seq.frames.size(), 95u);  // cam1 has 4 frames more: paired by stamp
  EXPECT_EQ(seq.unpaired_frames, 4);
  EXPECT_EQ(seq.imu.size(), 1141u);
  EXPECT_GT(seq.ground_truth.size(), 90u);
  EXPECT_NEAR(seq.calibration.cam0.fx, 458.654, 1e-9);
  EXPECT_NEAR(seq.calibration.cam1.distortion[0], -0.28368365, 1e-12);
  EXPECT_NEAR(seq.calibration.imu.gyro_noise_density, 1.6968e-4, 1e-12);
  EXPECT_TRUE(std::is_sorted(seq.frames.begin(), seq.frames.end(),
                             [](const auto& a, const auto& b) { return a.stamp_ns < b.stamp_ns; }));
}

// The vertical offset [px] between a left patch and the right image around its match, to
// a fraction of a pixel (sum of absolute differences, parabola through the best three).
double row_offset(const std::vector<std::uint8_t>& left, const std::vector<std::uint8_t>& right, int w, int h,
                  const Eigen::Vector2d& uv, double right_u) {
  constexpr int kRadius = 5, kSearch = 3;
  const int u = static_cast<int>(uv.x()), v = static_cast<int>(uv.y()),
            ur = static_cast<int>(std::lround(right_u));
  if (u - kRadius < 0 || ur - kRadius < 0 || u + kRadius >= w || v - kRadius - kSearch < 0 ||
      v + kRadius + kSearch >= h) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  std::array<double, 2 * kSearch + 1> cost{};
  for (int dy = -kSearch; dy <= kSearch; ++dy) {
    for (int y = -kRadius; y <= kRadius; ++y) {
      for (int x = -kRadius; x <= kRadius; ++x) {
        cost[dy + kSearch] +=
            std::abs(int(left[(v + y) * w + u + x]) - int(right[(v + y + dy) * w + ur + x]));
      }
    }
  }
  const int best = static_cast<int>(std::min_element(cost.begin(), cost.end()) - cost.begin());
  if (best == 0 || best == 2 * kSearch) return std::numeric_limits<double>::quiet_NaN();
  const double c0 = cost[best - 1], c1 = cost[best], c2 = cost[best + 1];
  const double d = c0 - 2 * c1 + c2;
  return best - kSearch + (d > 0 ? 0.5 * (c0 - c2) / d : 0.0);
}

// After rectification, stereo matches lie on the same row and the baseline is EuRoC's
// 11 cm: the rectification agrees with the calibration.
TEST(StereoRectifier, PutsStereoMatchesOnTheSameRow) {
  SKIP_WITHOUT_SLICE();
  const auto seq = read_euroc((kSlice / "mav0").string());
  const rig::StereoRectifier rectifier(seq.calibration);
  const rig::RectifiedStereo& r = rectifier.rectified();
  EXPECT_NEAR(r.baseline_m, 0.110, 0.002);
  const rig::RectifiedStereo without_maps = rig::rectified_stereo(seq.calibration);
  EXPECT_EQ(without_maps.fx, r.fx);
  EXPECT_EQ(without_maps.baseline_m, r.baseline_m);
  EXPECT_TRUE(without_maps.T_SC1.isApprox(r.T_SC1, 0));
  // The rectified camera 1 still looks where cam0 does (a rotation of a degree or so).
  const Eigen::Matrix3d R_cam0 = seq.calibration.cam0.T_BS.linear();
  EXPECT_LT(Eigen::AngleAxisd(R_cam0.transpose() * r.T_SC1.linear()).angle(), 0.05);

  const int w = r.width, h = r.height;
  estimator::vio::FrontendOptions options;
  options.stereo_max_row_error_px = 4;  // generous: the test measures the row error
  const estimator::vio::StereoFrontend frontend(options, {r.fx, r.fy, r.cx, r.cy, r.baseline_m, w, h});
  std::vector<double> row_errors;
  for (std::size_t f = 0; f < seq.frames.size(); f += 10) {
    const auto raw_left = load_mono8(seq.frames[f].left_path, w, h);
    const auto raw_right = load_mono8(seq.frames[f].right_path, w, h);
    std::vector<std::uint8_t> left(raw_left.size()), right(raw_right.size());
    rectifier.rectify(raw_left.data(), raw_right.data(), left.data(), right.data());
    auto keypoints = frontend.detect_keypoints({w, h, w, left.data()});
    const auto right_keypoints = frontend.detect_keypoints({w, h, w, right.data()});
    frontend.match_stereo(keypoints, right_keypoints);
    frontend.refine_stereo({w, h, w, left.data()}, {w, h, w, right.data()}, keypoints);
    for (const auto& k : keypoints) {
      if (!k.has_stereo()) continue;
      const double dy = row_offset(left, right, w, h, k.uv, k.right_u);
      if (std::isfinite(dy)) row_errors.push_back(std::abs(dy));
    }
  }
  ASSERT_GT(row_errors.size(), 500u);
  std::nth_element(row_errors.begin(), row_errors.begin() + row_errors.size() / 2, row_errors.end());
  const double median = row_errors[row_errors.size() / 2];
  RecordProperty("median_row_error_px", std::to_string(median));
  EXPECT_LT(median, 0.5);
}

TEST(EurocDataset, NamesWhatIsMissingOrMalformed) {
  test::TempDir dir;
  EXPECT_THAT([&] { read_euroc((dir.path() / "nothing").string()); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("not a folder")));
  SKIP_WITHOUT_SLICE();
  // A copy of the slice's calibration with a broken IMU file.
  const fs::path mav0 = dir.path() / "mav0";
  for (const char* sensor : {"cam0", "cam1", "imu0"}) {
    fs::create_directories(mav0 / sensor);
    fs::copy_file(kSlice / "mav0" / sensor / "sensor.yaml", mav0 / sensor / "sensor.yaml");
  }
  for (const char* cam : {"cam0", "cam1"}) std::ofstream(mav0 / cam / "data.csv") << "#timestamp,filename\n";
  std::ofstream(mav0 / "imu0" / "data.csv") << "#header\n1,0,0,0,0,0,9.8\n2,0,0,x,0,0,9.8\n";
  EXPECT_THAT([&] { read_euroc(mav0.string()); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("imu0/data.csv:3: column 4 ('x')")));
  std::ofstream(mav0 / "cam1" / "sensor.yaml") << "%YAML:1.0\ncamera_model: pinhole\n";
  EXPECT_THAT([&] { read_euroc(mav0.string()); }, ::testing::ThrowsMessage<std::runtime_error>(HasSubstr(
                                                      "cam1/sensor.yaml:2:1: distortion_model: missing")));
  EXPECT_THAT([&] { load_mono8((mav0 / "missing.png").string(), 752, 480); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("missing.png: missing")));
}

}  // namespace
}  // namespace canopy::dataset
