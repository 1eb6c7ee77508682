#include "canopy/depth/stereo_matcher.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc/disparity_filter.hpp>

#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

namespace canopy::depth {

namespace {

const std::map<std::string, int>& modes() {
  static const std::map<std::string, int> table{{"sgbm", cv::StereoSGBM::MODE_SGBM},
                                                {"hh", cv::StereoSGBM::MODE_HH},
                                                {"3way", cv::StereoSGBM::MODE_SGBM_3WAY},
                                                {"hh4", cv::StereoSGBM::MODE_HH4}};
  return table;
}

cv::Mat wrap(const ImageView8& image) {
  return cv::Mat(image.height, image.width, image.channels == 3 ? CV_8UC3 : CV_8UC1,
                 const_cast<std::uint8_t*>(image.data), image.step);
}

}  // namespace

bool SgbmOptions::IsValid(std::string* error) const {
  const auto fail = [error](const auto&... parts) { return invalid(error, "SgbmOptions: ", parts...); };
  if (!modes().contains(mode)) return fail("mode '", mode, "' is not one of sgbm, hh, 3way, hh4");
  if (num_disparities <= 0 || num_disparities % 16 != 0)
    return fail("num_disparities must be a positive multiple of 16, got ", num_disparities);
  if (block_size < 1 || block_size % 2 == 0 || block_size > 51)
    return fail("block_size must be odd, 1 … 51, got ", block_size);
  if (p1 < 0 || p2 < 0 || (p2 != 0 && p2 <= p1))
    return fail("need 0 <= p1 < p2 (or both 0 for defaults), got ", p1, " and ", p2);
  for (const auto& [name, value] : {std::pair{"uniqueness_ratio", uniqueness_ratio},
                                    {"speckle_window", speckle_window},
                                    {"speckle_range", speckle_range},
                                    {"pre_filter_cap", pre_filter_cap}})
    if (value < 0) return fail(name, " must be >= 0, got ", value);
  if (!(downscale >= 0.25 && downscale <= 1.0))
    return fail("downscale must be in [0.25, 1], got ", downscale);
  if (wls && !(wls_lambda > 0 && wls_sigma > 0))
    return fail("wls_lambda and wls_sigma must be > 0, got ", wls_lambda, " and ", wls_sigma);
  return true;
}

struct StereoMatcher::Impl {
  cv::Ptr<cv::StereoSGBM> left;
  cv::Ptr<cv::StereoMatcher> right;  // for WLS only
  cv::Ptr<cv::ximgproc::DisparityWLSFilter> wls;
  int channels = 0;
};

StereoMatcher::StereoMatcher(const SgbmOptions& options) : options_(options), impl_(new Impl) {
  std::string error;
  if (!options.IsValid(&error)) {
    delete impl_;
    throw std::invalid_argument(error);
  }
}

StereoMatcher::~StereoMatcher() { delete impl_; }

std::vector<float> StereoMatcher::disparity(const ImageView8& left, const ImageView8& right) {
  if (left.data == nullptr || right.data == nullptr || left.width <= 0 || left.height <= 0)
    throw std::invalid_argument("StereoMatcher: empty image");
  if (left.width != right.width || left.height != right.height || left.channels != right.channels)
    throw std::invalid_argument(
        "StereoMatcher: left " + std::to_string(left.width) + "×" + std::to_string(left.height) + "×" +
        std::to_string(left.channels) + " and right " + std::to_string(right.width) + "×" +
        std::to_string(right.height) + "×" + std::to_string(right.channels) + " differ");
  if (left.channels != 1 && left.channels != 3)
    throw std::invalid_argument("StereoMatcher: need 1 or 3 channels");
  const SgbmOptions& o = options_;
  if (!impl_->left || impl_->channels != left.channels) {
    const int area = left.channels * o.block_size * o.block_size;
    impl_->left =
        cv::StereoSGBM::create(o.min_disparity, o.num_disparities, o.block_size, o.p1 > 0 ? o.p1 : 8 * area,
                               o.p2 > 0 ? o.p2 : 32 * area, o.disp12_max_diff, o.pre_filter_cap,
                               o.uniqueness_ratio, o.speckle_window, o.speckle_range, modes().at(o.mode));
    impl_->channels = left.channels;
    if (o.wls) {
      impl_->wls = cv::ximgproc::createDisparityWLSFilter(impl_->left);
      impl_->wls->setLambda(o.wls_lambda);
      impl_->wls->setSigmaColor(o.wls_sigma);
      impl_->right = cv::ximgproc::createRightMatcher(impl_->left);
    }
  }
  cv::Mat l = wrap(left), r = wrap(right);
  const bool scaled = o.downscale < 1.0;
  if (scaled) {
    cv::resize(l, l, cv::Size(), o.downscale, o.downscale, cv::INTER_AREA);
    cv::resize(r, r, cv::Size(), o.downscale, o.downscale, cv::INTER_AREA);
  }
  cv::Mat raw;  // CV_16S, disparity × 16
  impl_->left->compute(l, r, raw);
  if (o.wls) {
    cv::Mat raw_right, filtered;
    impl_->right->compute(r, l, raw_right);
    impl_->wls->filter(raw, l, filtered, raw_right);
    raw = filtered;
  }
  const int invalid = (o.min_disparity - 1) * 16;  // OpenCV's mark for "no match"
  cv::Mat disparity(raw.size(), CV_32F);
  for (int y = 0; y < raw.rows; ++y) {
    const auto* in = raw.ptr<std::int16_t>(y);
    auto* out = disparity.ptr<float>(y);
    for (int x = 0; x < raw.cols; ++x)
      out[x] = in[x] <= invalid ? std::numeric_limits<float>::quiet_NaN() : in[x] / 16.0F;
  }
  if (scaled) {
    // Nearest neighbour keeps NaN from spreading; disparities scale with the width.
    cv::Mat full;
    cv::resize(disparity, full, cv::Size(left.width, left.height), 0, 0, cv::INTER_NEAREST);
    disparity = full / o.downscale;
  }
  return std::vector<float>(disparity.begin<float>(), disparity.end<float>());
}

std::vector<float> depth_from_disparity(const std::vector<float>& disparity, double fx, double baseline_m,
                                        double max_range_m) {
  std::vector<float> depth(disparity.size());
  const double fb = fx * baseline_m;
  for (std::size_t i = 0; i < disparity.size(); ++i) {
    const float d = disparity[i];
    if (!(d > 0)) {
      depth[i] = std::numeric_limits<float>::quiet_NaN();
      continue;
    }
    const double z = fb / d;
    depth[i] =
        max_range_m > 0 && z > max_range_m ? std::numeric_limits<float>::infinity() : static_cast<float>(z);
  }
  return depth;
}

}  // namespace canopy::depth
