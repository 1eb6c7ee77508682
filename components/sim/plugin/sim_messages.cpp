#include "sim_messages.hpp"

#include <cstring>

#include "canopy/msgs/depth_frame.hpp"
#include "canopy/msgs/eigen.hpp"
#include "canopy/msgs/stamp.hpp"
#include "canopy/msgs/stereo_frame.hpp"
#include "canopy/msgs/transforms.hpp"

namespace canopy::sim {

namespace {

std_msgs::msg::Header header(Time stamp, const char* frame) {
  std_msgs::msg::Header h;
  h.stamp(msgs::to_msg(stamp));
  h.frame_id(frame);
  return h;
}

// The rendered pair is rectified by construction: its pinhole intrinsics and baseline.
msgs::RectifiedPinhole rectified_pinhole(const StereoRig& rig) {
  const PinholeCamera& c = rig.camera;
  return {c.width, c.height, c.fx, c.fy, c.cx, c.cy, rig.baseline_m};
}

}  // namespace

visualization_msgs::msg::MarkerArray tree_markers(const Forest& forest, Time stamp) {
  visualization_msgs::msg::MarkerArray array;
  for (std::size_t i = 0; i < forest.trees.size(); ++i) {
    const Tree& t = forest.trees[i];
    visualization_msgs::msg::Marker m;
    m.header(header(stamp, "W"));
    m.ns("trees");
    m.id(static_cast<std::int32_t>(i));
    m.type(3);  // CYLINDER
    m.pose().position().x(t.x);
    m.pose().position().y(t.y);
    m.pose().position().z(t.height / 2);
    m.pose().orientation().w(1);
    m.scale().x(2 * t.radius);
    m.scale().y(2 * t.radius);
    m.scale().z(t.height);
    m.color().r(0.45f);
    m.color().g(0.3f);
    m.color().b(0.15f);
    m.color().a(1.0f);
    array.markers().push_back(std::move(m));
  }
  return array;
}

rosgraph_msgs::msg::Clock clock_message(Time stamp) {
  rosgraph_msgs::msg::Clock clock;
  clock.clock(msgs::to_msg(stamp));
  return clock;
}

sensor_msgs::msg::Imu imu_message(const ImuSample& sample, const ImuNoise& noise, double rate_hz,
                                  Time stamp) {
  sensor_msgs::msg::Imu imu;
  imu.header(header(stamp, "S"));
  imu.orientation().w(1);
  imu.orientation_covariance()[0] = -1;  // ROS: no orientation estimate
  imu.angular_velocity(msgs::to_vector3(sample.angular_velocity));
  imu.linear_acceleration(msgs::to_vector3(sample.linear_acceleration));
  const double gyro_var = noise.gyro_noise_density * noise.gyro_noise_density * rate_hz;
  const double accel_var = noise.accel_noise_density * noise.accel_noise_density * rate_hz;
  for (int i = 0; i < 3; ++i) {
    imu.angular_velocity_covariance()[static_cast<std::size_t>(4 * i)] = gyro_var;
    imu.linear_acceleration_covariance()[static_cast<std::size_t>(4 * i)] = accel_var;
  }
  return imu;
}

nav_msgs::msg::Odometry odometry_message(const QuadrotorState& s, Time stamp) {
  nav_msgs::msg::Odometry odometry;
  odometry.header(header(stamp, "W"));
  odometry.child_frame_id("S");
  odometry.pose().pose().position(msgs::to_point(s.position));
  odometry.pose().pose().orientation(msgs::to_quaternion(s.attitude));
  odometry.twist().twist().linear(
      msgs::to_vector3(s.attitude.conjugate() * s.velocity));  // ROS: twist in child frame
  odometry.twist().twist().angular(msgs::to_vector3(s.body_rate));
  return odometry;
}

canopy_msgs::msg::SimStatus status_message(const Simulator& simulator, Time stamp) {
  canopy_msgs::msg::SimStatus status;
  status.header(header(stamp, "W"));
  status.collisions(simulator.collisions());
  status.in_contact(simulator.in_contact());
  if (const auto& last = simulator.last_contact()) {
    status.last_contact(msgs::to_point(last->position));
    status.last_contact_with(last->with);
  }
  return status;
}

canopy_msgs::msg::DepthFrame depth_message(const StereoImages& images, const StereoRig& rig,
                                           double max_range_m, Time stamp) {
  return msgs::depth_frame(images.depth, msgs::rectified_camera_info(rectified_pinhole(rig), 1, stamp),
                           max_range_m);
}

tf2_msgs::msg::TFMessage rig_transforms(const StereoRig& rig, Time stamp) {
  return msgs::tf_message({{"S", "C1", rig.T_SC1}, {"S", "C2", rig.T_SC2()}}, stamp);
}

canopy_msgs::msg::StereoFrame stereo_message(StereoImages images, const StereoRig& rig, Time stamp) {
  return msgs::stereo_frame(std::move(images.left), std::move(images.right), rectified_pinhole(rig), stamp);
}

}  // namespace canopy::sim
