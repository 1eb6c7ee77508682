# canopy_msgs/msg/StereoFrame: one rectified stereo pair, both images exposed at one time.
# Generated from idl/canopy_msgs/msg/StereoFrame.idl by idl/codegen/idl_codegen.py.

std_msgs/Header header  # stamp: exposure time; frame_id: camera 1 (left) frame C1
sensor_msgs/Image left  # camera 1, rectified (mono8 or rgb8)
sensor_msgs/Image right  # camera 2, rectified, same size and encoding as left
sensor_msgs/CameraInfo left_info  # rectified intrinsics: p = [fx 0 cx 0; 0 fy cy 0; 0 0 1 0]
sensor_msgs/CameraInfo right_info  # p[3] = -fx * baseline [m·px]: baseline = -p[3] / p[0]
