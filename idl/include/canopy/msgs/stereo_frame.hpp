// A rectified stereo pair as canopy_msgs/StereoFrame carries it: building one from two
// mono8 images and the pinhole intrinsics (CameraInfo P = [fx 0 cx Tx; 0 fy cy 0; 0 0 1 0],
// Tx = −fx·baseline for camera 2), and reading the intrinsics back.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "canopy/time.hpp"
#include "canopy_msgs/msg/StereoFrame.h"

namespace canopy::msgs {

struct RectifiedPinhole {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0, baseline_m = 0;
};

// Frames "C1" and "C2"; the images are width × height mono8, row by row.
canopy_msgs::msg::StereoFrame stereo_frame(std::vector<std::uint8_t> left, std::vector<std::uint8_t> right,
                                           const RectifiedPinhole& camera, Time stamp);

// The CameraInfo of camera 1 ("C1", Tx = 0) or camera 2 ("C2", Tx = −fx·baseline).
sensor_msgs::msg::CameraInfo rectified_camera_info(const RectifiedPinhole& camera, int camera_number,
                                                   Time stamp);

// The intrinsics from left_info.p, the baseline −right_info.p[3] / right_info.p[0] and the
// left image's size; "" in `error` when they are usable (fx, fy, baseline > 0, finite).
RectifiedPinhole rectified_pinhole(const canopy_msgs::msg::StereoFrame& frame, std::string* error);

}  // namespace canopy::msgs
