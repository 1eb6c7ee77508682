#include "canopy/depth/learned_stereo.hpp"

#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace canopy::depth {

namespace {

cv::Mat grey(const ImageView8& image) {
  const cv::Mat m(image.height, image.width, image.channels == 3 ? CV_8UC3 : CV_8UC1,
                  const_cast<std::uint8_t*>(image.data), image.step);
  if (image.channels == 1) return m;
  cv::Mat out;
  cv::cvtColor(m, out, cv::COLOR_BGR2GRAY);
  return out;
}

std::string shape_of(const cv::Mat& m) {
  std::ostringstream s;
  s << "[";
  for (int d = 0; d < m.dims; ++d) s << (d ? ", " : "") << m.size[d];
  s << "]";
  return s.str();
}

}  // namespace

bool LearnedStereoOptions::IsValid(std::string* error) const {
  const auto fail = [error](const auto&... parts) {
    return invalid(error, "LearnedStereoOptions: ", parts...);
  };
  if (model_path.empty()) return fail("model_path is empty (an ONNX file is needed)");
  if (input_width < 1 || input_height < 1)
    return fail("input_width and input_height must be >= 1, got ", input_width, " and ", input_height);
  if (!(scale > 0)) return fail("scale must be > 0, got ", scale);
  if (!(stddev > 0)) return fail("stddev must be > 0, got ", stddev);
  if (!std::isfinite(mean)) return fail("mean must be finite, got ", mean);
  if (output != "disparity" && output != "depth")
    return fail("output must be disparity or depth, got '", output, "'");
  if (!(output_scale > 0)) return fail("output_scale must be > 0, got ", output_scale);
  return true;
}

struct LearnedStereo::Impl {
  cv::dnn::Net net;
};

LearnedStereo::LearnedStereo(const LearnedStereoOptions& options)
    : options_(options), impl_(std::make_unique<Impl>()) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  const std::string& path = options.model_path;
  if (!std::filesystem::is_regular_file(path))
    throw std::invalid_argument("ONNX model '" + path + "' does not exist");
  try {
    impl_->net = cv::dnn::readNetFromONNX(path);
  } catch (const cv::Exception& e) {
    throw std::invalid_argument("ONNX model '" + path + "' cannot be read: " + e.msg);
  }
  if (impl_->net.empty()) throw std::invalid_argument("ONNX model '" + path + "' cannot be read");
  impl_->net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  impl_->net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  // One inference on a blank input: the output must be one map of the input size.
  const int shape[] = {1, 2, options.input_height, options.input_width};
  cv::Mat probe(4, shape, CV_32F, cv::Scalar(0));
  cv::Mat out;
  try {
    impl_->net.setInput(probe);
    out = impl_->net.forward();
  } catch (const cv::Exception& e) {
    throw std::invalid_argument("ONNX model '" + path + "' does not run on a 1 × 2 × " +
                                std::to_string(options.input_height) + " × " +
                                std::to_string(options.input_width) + " input: " + e.msg);
  }
  const bool ok = (out.dims == 4 && out.size[0] == 1 && out.size[1] == 1 &&
                   out.size[2] == options.input_height && out.size[3] == options.input_width) ||
                  (out.dims == 3 && out.size[0] == 1 && out.size[1] == options.input_height &&
                   out.size[2] == options.input_width);
  if (!ok) {
    throw std::invalid_argument("ONNX model '" + path + "' returns shape " + shape_of(out) +
                                ", expected [1, 1, " + std::to_string(options.input_height) + ", " +
                                std::to_string(options.input_width) + "] (or [1, H, W])");
  }
}

LearnedStereo::~LearnedStereo() = default;

std::vector<float> LearnedStereo::infer(const ImageView8& left, const ImageView8& right) {
  if (left.data == nullptr || right.data == nullptr || left.width != right.width ||
      left.height != right.height || left.channels != right.channels || left.width <= 0 || left.height <= 0) {
    throw std::invalid_argument("LearnedStereo: the left and right images must be non-empty and of one size");
  }
  const LearnedStereoOptions& o = options_;
  const cv::Size input(o.input_width, o.input_height);
  const int shape[] = {1, 2, o.input_height, o.input_width};
  cv::Mat blob(4, shape, CV_32F);
  int channel = 0;
  for (const ImageView8* side : {&left, &right}) {
    cv::Mat resized;
    cv::resize(grey(*side), resized, input, 0, 0, cv::INTER_AREA);
    cv::Mat plane(o.input_height, o.input_width, CV_32F, blob.ptr<float>(0, channel++));
    resized.convertTo(plane, CV_32F, o.scale / o.stddev, -o.mean / o.stddev);
  }
  impl_->net.setInput(blob);
  const cv::Mat out = impl_->net.forward();
  cv::Mat map(o.input_height, o.input_width, CV_32F, const_cast<float*>(out.ptr<float>()));
  cv::Mat full;
  cv::resize(map, full, cv::Size(left.width, left.height), 0, 0, cv::INTER_LINEAR);
  const double factor =
      o.output_scale * (o.output == "disparity" ? static_cast<double>(left.width) / o.input_width : 1.0);
  std::vector<float> result(full.begin<float>(), full.end<float>());
  for (float& v : result) {
    v = static_cast<float>(v * factor);
    if (!(v > 0) || !std::isfinite(v)) v = std::numeric_limits<float>::quiet_NaN();
  }
  return result;
}

}  // namespace canopy::depth
