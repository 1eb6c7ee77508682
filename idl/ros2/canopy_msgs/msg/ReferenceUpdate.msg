# canopy_msgs/msg/ReferenceUpdate: odometry and the anchored reference from the same
# Generated from idl/canopy_msgs/msg/ReferenceUpdate.idl by idl/codegen/idl_codegen.py.

std_msgs/Header header  # stamp: the odometry's; frame_id: world W
nav_msgs/Odometry odometry  # latest state estimate (pose in W, twist in S)
Trajectory trajectory  # reference, deformed to the current estimates
