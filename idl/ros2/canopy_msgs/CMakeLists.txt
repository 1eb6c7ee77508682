# ROS 2 package of Canopy's own messages (not part of Canopy's build: copy this
# folder into a ROS 2 workspace and `colcon build`). The .msg files are generated
# from ../../canopy_msgs/msg/*.idl; Canopy's tests check they are up to date.
cmake_minimum_required(VERSION 3.8)
project(canopy_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)
find_package(sensor_msgs REQUIRED)
find_package(nav_msgs REQUIRED)
find_package(octomap_msgs REQUIRED)

file(GLOB msg_files RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} msg/*.msg)
rosidl_generate_interfaces(${PROJECT_NAME} ${msg_files}
  DEPENDENCIES builtin_interfaces std_msgs geometry_msgs sensor_msgs nav_msgs octomap_msgs)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
