// Eigen <-> geometry_msgs conversions, so components rarely touch raw accessors.
// Poses follow the design's convention: Pose(T_AB) has position = B's origin in A
// and orientation = q_AB (Hamilton).
#pragma once

#include <Eigen/Geometry>

#include "geometry_msgs/msg/Point.h"
#include "geometry_msgs/msg/Pose.h"
#include "geometry_msgs/msg/Quaternion.h"
#include "geometry_msgs/msg/Transform.h"
#include "geometry_msgs/msg/Vector3.h"

namespace canopy::msgs {

inline Eigen::Vector3d to_eigen(const geometry_msgs::msg::Vector3& v) { return {v.x(), v.y(), v.z()}; }
inline Eigen::Vector3d to_eigen(const geometry_msgs::msg::Point& p) { return {p.x(), p.y(), p.z()}; }
inline Eigen::Quaterniond to_eigen(const geometry_msgs::msg::Quaternion& q) {
  return Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z());
}
inline Eigen::Isometry3d to_isometry(const Eigen::Quaterniond& rotation, const Eigen::Vector3d& translation) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = rotation.normalized().toRotationMatrix();
  t.translation() = translation;
  return t;
}
inline Eigen::Isometry3d to_eigen(const geometry_msgs::msg::Pose& pose) {
  return to_isometry(to_eigen(pose.orientation()), to_eigen(pose.position()));
}
inline Eigen::Isometry3d to_eigen(const geometry_msgs::msg::Transform& transform) {
  return to_isometry(to_eigen(transform.rotation()), to_eigen(transform.translation()));
}

inline geometry_msgs::msg::Vector3 to_vector3(const Eigen::Vector3d& v) {
  geometry_msgs::msg::Vector3 m;
  m.x(v.x());
  m.y(v.y());
  m.z(v.z());
  return m;
}
inline geometry_msgs::msg::Point to_point(const Eigen::Vector3d& v) {
  geometry_msgs::msg::Point m;
  m.x(v.x());
  m.y(v.y());
  m.z(v.z());
  return m;
}
inline geometry_msgs::msg::Quaternion to_quaternion(const Eigen::Quaterniond& q) {
  geometry_msgs::msg::Quaternion m;
  m.x(q.x());
  m.y(q.y());
  m.z(q.z());
  m.w(q.w());
  return m;
}
inline geometry_msgs::msg::Pose to_pose(const Eigen::Isometry3d& t) {
  geometry_msgs::msg::Pose m;
  m.position(to_point(t.translation()));
  m.orientation(to_quaternion(Eigen::Quaterniond(t.rotation())));
  return m;
}
inline geometry_msgs::msg::Transform to_transform(const Eigen::Isometry3d& t) {
  geometry_msgs::msg::Transform m;
  m.translation(to_vector3(t.translation()));
  m.rotation(to_quaternion(Eigen::Quaterniond(t.rotation())));
  return m;
}

}  // namespace canopy::msgs
