#include "canopy/msgs/stereo_frame.hpp"

#include <cmath>

#include "canopy/msgs/stamp.hpp"

namespace canopy::msgs {

namespace {

std_msgs::msg::Header header(Time stamp, const char* frame) {
  std_msgs::msg::Header h;
  h.stamp(to_msg(stamp));
  h.frame_id(frame);
  return h;
}

sensor_msgs::msg::Image mono8(std::vector<std::uint8_t> pixels, const RectifiedPinhole& c, Time stamp,
                              const char* frame) {
  sensor_msgs::msg::Image image;
  image.header(header(stamp, frame));
  image.width(static_cast<std::uint32_t>(c.width));
  image.height(static_cast<std::uint32_t>(c.height));
  image.encoding("mono8");
  image.step(static_cast<std::uint32_t>(c.width));
  image.data(std::move(pixels));
  return image;
}

sensor_msgs::msg::CameraInfo camera_info(const RectifiedPinhole& c, double tx, Time stamp,
                                         const char* frame) {
  sensor_msgs::msg::CameraInfo info;
  info.header(header(stamp, frame));
  info.width(static_cast<std::uint32_t>(c.width));
  info.height(static_cast<std::uint32_t>(c.height));
  info.distortion_model("plumb_bob");
  info.d(std::vector<double>(5, 0.0));  // rectified
  info.k({c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1});
  info.r({1, 0, 0, 0, 1, 0, 0, 0, 1});
  info.p({c.fx, 0, c.cx, tx, 0, c.fy, c.cy, 0, 0, 0, 1, 0});
  return info;
}

}  // namespace

sensor_msgs::msg::CameraInfo rectified_camera_info(const RectifiedPinhole& camera, int camera_number,
                                                   Time stamp) {
  return camera_number == 1 ? camera_info(camera, 0.0, stamp, "C1")
                            : camera_info(camera, -camera.fx * camera.baseline_m, stamp, "C2");
}

canopy_msgs::msg::StereoFrame stereo_frame(std::vector<std::uint8_t> left, std::vector<std::uint8_t> right,
                                           const RectifiedPinhole& camera, Time stamp) {
  canopy_msgs::msg::StereoFrame frame;
  frame.header(header(stamp, "C1"));
  frame.left(mono8(std::move(left), camera, stamp, "C1"));
  frame.right(mono8(std::move(right), camera, stamp, "C2"));
  frame.left_info(rectified_camera_info(camera, 1, stamp));
  frame.right_info(rectified_camera_info(camera, 2, stamp));
  return frame;
}

RectifiedPinhole rectified_pinhole(const canopy_msgs::msg::StereoFrame& frame, std::string* error) {
  const auto& l = frame.left_info().p();
  const auto& r = frame.right_info().p();
  RectifiedPinhole c{
      static_cast<int>(frame.left().width()), static_cast<int>(frame.left().height()), l[0], l[5], l[2], l[6],
      r[0] > 0 ? -r[3] / r[0] : 0.0};
  const bool usable = c.fx > 0 && c.fy > 0 && c.baseline_m > 0 && std::isfinite(c.fx) &&
                      std::isfinite(c.fy) && std::isfinite(c.baseline_m) && std::isfinite(c.cx) &&
                      std::isfinite(c.cy);
  if (error) {
    *error = usable ? ""
                    : "no rectified calibration: left_info.p gives fx " + std::to_string(c.fx) + ", fy " +
                          std::to_string(c.fy) + "; −right_info.p[3]/p[0] gives baseline " +
                          std::to_string(c.baseline_m) + " (all must be finite and > 0)";
  }
  return c;
}

}  // namespace canopy::msgs
