// A depth image as canopy_msgs/DepthFrame carries it: built from 32FC1 metres, the
// camera's CameraInfo and the range, and its pinhole intrinsics read back.
#pragma once

#include <string>
#include <vector>

#include "canopy/time.hpp"
#include "canopy_msgs/msg/DepthFrame.h"

namespace canopy::msgs {

struct PinholeIntrinsics {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
};

// `depth` has info.width() × info.height() values, row by row; header and frame_id
// come from `info`.
canopy_msgs::msg::DepthFrame depth_frame(const std::vector<float>& depth,
                                         const sensor_msgs::msg::CameraInfo& info, double max_range_m);

// The intrinsics from info.k and the depth image's size; "" in `error` when they are
// usable: fx, fy > 0 and finite, info's size equal to the image's, max_range_m ≥ 0.
PinholeIntrinsics depth_intrinsics(const canopy_msgs::msg::DepthFrame& frame, std::string* error);

}  // namespace canopy::msgs
