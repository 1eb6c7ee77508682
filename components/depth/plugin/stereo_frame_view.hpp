// What both stereo depth adapters need from a StereoFrame: views of its images, its
// calibration, and the depth image message to answer with.
#pragma once

#include <vector>

#include "canopy/depth/stereo_matcher.hpp"
#include "canopy/msgs/canopy_msgs/DepthFrame.hpp"
#include "canopy/msgs/canopy_msgs/StereoFrame.hpp"
#include "canopy/msgs/sensor_msgs/Image.hpp"

namespace canopy::depth {

// A view of a mono8 / bgr8 / rgb8 image; throws std::invalid_argument saying what is wrong.
ImageView8 view_of(const sensor_msgs::msg::Image& image, const char* side);

struct StereoCalibration {
  double fx = 0, baseline_m = 0;
};
// fx and baseline as msgs::rectified_pinhole reads them; throws std::invalid_argument
// when the calibration is missing (≤ 0 or not finite).
StereoCalibration calibration_of(const canopy_msgs::msg::StereoFrame& frame);

// 32FC1 metres of the left camera, with the frame's header and left_info.
canopy_msgs::msg::DepthFrame depth_frame(const std::vector<float>& depth,
                                         const canopy_msgs::msg::StereoFrame& frame, double max_range_m);

}  // namespace canopy::depth
