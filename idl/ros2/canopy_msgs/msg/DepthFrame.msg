# canopy_msgs/msg/DepthFrame: a depth image with its camera and range (consumers need no camera parameters).
# Generated from idl/canopy_msgs/msg/DepthFrame.idl by idl/codegen/idl_codegen.py.

std_msgs/Header header  # stamp: exposure time; frame_id: the camera (its mount on /tf_static)
sensor_msgs/Image depth  # 32FC1 metres (REP 117): NaN no measurement, +Inf nothing within max_range_m
sensor_msgs/CameraInfo info  # intrinsics of the depth pixels: k = [fx 0 cx; 0 fy cy; 0 0 1]
float64 max_range_m  # depth farther than this is reported as +Inf (0: no cut)
