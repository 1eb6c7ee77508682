#include "canopy/msgs/depth_frame.hpp"

#include <cmath>
#include <cstring>

namespace canopy::msgs {

canopy_msgs::msg::DepthFrame depth_frame(const std::vector<float>& depth,
                                         const sensor_msgs::msg::CameraInfo& info, double max_range_m) {
  canopy_msgs::msg::DepthFrame frame;
  frame.header(info.header());
  frame.info(info);
  frame.max_range_m(max_range_m);
  sensor_msgs::msg::Image& image = frame.depth();
  image.header(info.header());
  image.width(info.width());
  image.height(info.height());
  image.encoding("32FC1");
  image.step(info.width() * 4);
  image.data().resize(depth.size() * sizeof(float));
  std::memcpy(image.data().data(), depth.data(), image.data().size());
  return frame;
}

PinholeIntrinsics depth_intrinsics(const canopy_msgs::msg::DepthFrame& frame, std::string* error) {
  const auto& k = frame.info().k();
  const PinholeIntrinsics c{static_cast<int>(frame.depth().width()),
                            static_cast<int>(frame.depth().height()),
                            k[0],
                            k[4],
                            k[2],
                            k[5]};
  std::string problem;
  if (!(c.fx > 0 && c.fy > 0 && std::isfinite(c.fx) && std::isfinite(c.fy) && std::isfinite(c.cx) &&
        std::isfinite(c.cy))) {
    problem = "info.k gives fx " + std::to_string(c.fx) + ", fy " + std::to_string(c.fy) + ", cx " +
              std::to_string(c.cx) + ", cy " + std::to_string(c.cy) + " (fx, fy must be finite and > 0)";
  } else if (frame.info().width() != frame.depth().width() ||
             frame.info().height() != frame.depth().height()) {
    problem = "info is " + std::to_string(frame.info().width()) + "×" +
              std::to_string(frame.info().height()) + " but the depth image " + std::to_string(c.width) +
              "×" + std::to_string(c.height);
  } else if (!(frame.max_range_m() >= 0)) {
    problem = "max_range_m is " + std::to_string(frame.max_range_m()) + " (must be ≥ 0; 0: no cut)";
  }
  if (error) *error = problem;
  return c;
}

}  // namespace canopy::msgs
