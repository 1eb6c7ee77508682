#include "stereo_frame_view.hpp"

#include <cstring>
#include <stdexcept>
#include <string>

#include "canopy/msgs/depth_frame.hpp"
#include "canopy/msgs/stereo_frame.hpp"

namespace canopy::depth {

ImageView8 view_of(const sensor_msgs::msg::Image& image, const char* side) {
  const std::string& encoding = image.encoding();
  const int channels = encoding == "mono8" ? 1 : (encoding == "bgr8" || encoding == "rgb8") ? 3 : 0;
  if (channels == 0)
    throw std::invalid_argument(std::string(side) + " image has encoding '" + encoding +
                                "' (need mono8, bgr8 or rgb8)");
  const std::size_t need = static_cast<std::size_t>(image.step()) * image.height();
  if (image.width() == 0 || image.height() == 0 || image.step() < image.width() * channels ||
      image.data().size() < need) {
    throw std::invalid_argument(std::string(side) + " image " + std::to_string(image.width()) + "×" +
                                std::to_string(image.height()) + " (step " + std::to_string(image.step()) +
                                ") has " + std::to_string(image.data().size()) + " bytes of data");
  }
  return {static_cast<int>(image.width()), static_cast<int>(image.height()), channels, image.step(),
          image.data().data()};
}

StereoCalibration calibration_of(const canopy_msgs::msg::StereoFrame& frame) {
  std::string error;
  const msgs::RectifiedPinhole c = msgs::rectified_pinhole(frame, &error);
  if (!error.empty()) throw std::invalid_argument("stereo frame without calibration: " + error);
  return {c.fx, c.baseline_m};
}

canopy_msgs::msg::DepthFrame depth_frame(const std::vector<float>& depth,
                                         const canopy_msgs::msg::StereoFrame& frame, double max_range_m) {
  canopy_msgs::msg::DepthFrame out = msgs::depth_frame(depth, frame.left_info(), max_range_m);
  out.header(frame.header());
  out.depth().header(frame.header());
  return out;
}

}  // namespace canopy::depth
