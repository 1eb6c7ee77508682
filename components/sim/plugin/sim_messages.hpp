// Simulator state -> catalog messages (frames: W world, S body, C1 camera 1).
#pragma once

#include "canopy/msgs/canopy_msgs/DepthFrame.hpp"
#include "canopy/msgs/canopy_msgs/SimStatus.hpp"
#include "canopy/msgs/canopy_msgs/StereoFrame.hpp"
#include "canopy/msgs/nav_msgs/Odometry.hpp"
#include "canopy/msgs/rosgraph_msgs/Clock.hpp"
#include "canopy/msgs/sensor_msgs/Imu.hpp"
#include "canopy/msgs/tf2_msgs/TFMessage.hpp"
#include "canopy/msgs/visualization_msgs/MarkerArray.hpp"
#include "canopy/sim/simulator.hpp"
#include "canopy/time.hpp"

namespace canopy::sim {

visualization_msgs::msg::MarkerArray tree_markers(const Forest& forest, Time stamp);
rosgraph_msgs::msg::Clock clock_message(Time stamp);
// Covariances on the diagonal from the discrete white noise; orientation unknown (-1).
sensor_msgs::msg::Imu imu_message(const ImuSample& sample, const ImuNoise& noise, double rate_hz, Time stamp);
nav_msgs::msg::Odometry odometry_message(const QuadrotorState& state, Time stamp);
canopy_msgs::msg::SimStatus status_message(const Simulator& simulator, Time stamp);
// Camera 1's depth with its intrinsics; farther than max_range_m is +Inf.
canopy_msgs::msg::DepthFrame depth_message(const StereoImages& images, const StereoRig& rig,
                                           double max_range_m, Time stamp);
// The mounts of C1 and C2 in S, for /tf_static.
tf2_msgs::msg::TFMessage rig_transforms(const StereoRig& rig, Time stamp);
canopy_msgs::msg::StereoFrame stereo_message(StereoImages images, const StereoRig& rig, Time stamp);

}  // namespace canopy::sim
