// canopy-depth-eval: runs depth.sgbm's matcher on a stereo pair with ground truth and
// prints one JSON object of Middlebury-style metrics.
//   canopy-depth-eval --left L --right R --gt G [--gt-scale S] [--occlusion MASK]
//                     [--border PX] [--set param=value]…
// G: float TIFF disparity (scale 1) or 8/16-bit PNG (disparity × S); 0 = unknown.
// MASK: non-zero = not occluded. Parameters: those of SgbmOptions (mode,
// num_disparities, block_size, p1, p2, disp12_max_diff, pre_filter_cap,
// uniqueness_ratio, speckle_window, speckle_range, wls, wls_lambda, wls_sigma, downscale).
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cstdio>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>

#include "canopy/depth/disparity_metrics.hpp"
#include "canopy/depth/stereo_matcher.hpp"

namespace {

using canopy::depth::SgbmOptions;

void set_option(SgbmOptions& o, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos)
    throw std::invalid_argument("--set needs param=value, got '" + assignment + "'");
  const std::string key = assignment.substr(0, eq), value = assignment.substr(eq + 1);
  const std::map<std::string, std::function<void()>> setters{
      {"mode", [&] { o.mode = value; }},
      {"min_disparity", [&] { o.min_disparity = std::stoi(value); }},
      {"num_disparities", [&] { o.num_disparities = std::stoi(value); }},
      {"block_size", [&] { o.block_size = std::stoi(value); }},
      {"p1", [&] { o.p1 = std::stoi(value); }},
      {"p2", [&] { o.p2 = std::stoi(value); }},
      {"disp12_max_diff", [&] { o.disp12_max_diff = std::stoi(value); }},
      {"pre_filter_cap", [&] { o.pre_filter_cap = std::stoi(value); }},
      {"uniqueness_ratio", [&] { o.uniqueness_ratio = std::stoi(value); }},
      {"speckle_window", [&] { o.speckle_window = std::stoi(value); }},
      {"speckle_range", [&] { o.speckle_range = std::stoi(value); }},
      {"wls", [&] { o.wls = value == "true" || value == "1"; }},
      {"wls_lambda", [&] { o.wls_lambda = std::stod(value); }},
      {"wls_sigma", [&] { o.wls_sigma = std::stod(value); }},
      {"downscale", [&] { o.downscale = std::stod(value); }},
  };
  const auto it = setters.find(key);
  if (it == setters.end()) {
    std::string known;
    for (const auto& [name, setter] : setters) known += (known.empty() ? "" : ", ") + name;
    throw std::invalid_argument("unknown parameter '" + key + "' (known: " + known + ")");
  }
  it->second();
}

cv::Mat read(const std::string& path, int flags, const char* what) {
  if (path.empty()) throw std::invalid_argument(std::string("missing --") + what);
  cv::Mat image = cv::imread(path, flags);
  if (image.empty())
    throw std::invalid_argument(std::string("cannot read ") + what + " image '" + path + "'");
  return image;
}

canopy::depth::ImageView8 view(const cv::Mat& m) { return {m.cols, m.rows, m.channels(), m.step, m.data}; }

}  // namespace

int main(int argc, char** argv) {
  try {
    std::string left_path, right_path, gt_path, occlusion_path;
    double gt_scale = 1;
    int border = 0;
    SgbmOptions options;
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      auto next = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument(arg + " needs a value");
        return argv[++i];
      };
      if (arg == "--left")
        left_path = next();
      else if (arg == "--right")
        right_path = next();
      else if (arg == "--gt")
        gt_path = next();
      else if (arg == "--gt-scale")
        gt_scale = std::stod(next());
      else if (arg == "--occlusion")
        occlusion_path = next();
      else if (arg == "--border")
        border = std::stoi(next());
      else if (arg == "--set")
        set_option(options, next());
      else if (arg == "--help" || arg == "-h") {
        std::printf(
            "usage: canopy-depth-eval --left L --right R --gt G [--gt-scale S] [--occlusion MASK] "
            "[--border PX] [--set param=value]...\n");
        return 0;
      } else {
        throw std::invalid_argument("unknown argument '" + arg + "' (see --help)");
      }
    }
    if (!(gt_scale > 0)) throw std::invalid_argument("--gt-scale must be > 0");
    const cv::Mat left = read(left_path, cv::IMREAD_UNCHANGED, "left");
    const cv::Mat right = read(right_path, cv::IMREAD_UNCHANGED, "right");
    cv::Mat gt = read(gt_path, cv::IMREAD_UNCHANGED, "gt");
    if (gt.channels() != 1)
      throw std::invalid_argument("ground truth '" + gt_path + "' must have one channel");
    gt.convertTo(gt, CV_32F, 1.0 / gt_scale);
    if (gt.size() != left.size())
      throw std::invalid_argument("ground truth is " + std::to_string(gt.cols) + "×" +
                                  std::to_string(gt.rows) + ", the images " + std::to_string(left.cols) +
                                  "×" + std::to_string(left.rows));
    std::vector<std::uint8_t> non_occluded;
    if (!occlusion_path.empty()) {
      const cv::Mat mask = read(occlusion_path, cv::IMREAD_GRAYSCALE, "occlusion");
      if (mask.size() != left.size())
        throw std::invalid_argument("occlusion mask size differs from the images");
      non_occluded.assign(mask.begin<std::uint8_t>(), mask.end<std::uint8_t>());
    }
    canopy::depth::StereoMatcher matcher(options);
    const auto began = std::chrono::steady_clock::now();
    const std::vector<float> disparity = matcher.disparity(view(left), view(right));
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - began).count();
    const std::vector<float> truth(gt.begin<float>(), gt.end<float>());
    const auto m =
        canopy::depth::evaluate_disparity(disparity, truth, left.cols, left.rows, non_occluded, border);
    std::printf(
        "{\"bad_1px\":%.4f,\"bad_1px_nonocc\":%.4f,\"bad_2px\":%.4f,\"mae_px\":%.4f,\"density\":%.4f,"
        "\"pixels\":%zu,"
        "\"ms\":%.1f}\n",
        m.bad_1px, m.bad_1px_nonocc, m.bad_2px, m.mae_px, m.density, m.pixels, ms);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "canopy-depth-eval: %s\n", e.what());
    return 2;
  }
}
