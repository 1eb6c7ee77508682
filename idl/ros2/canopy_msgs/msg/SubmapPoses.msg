# canopy_msgs/msg/SubmapPoses: the poses of all submaps after an estimator update.
# Generated from idl/canopy_msgs/msg/SubmapPoses.idl by idl/codegen/idl_codegen.py.

std_msgs/Header header  # stamp: estimator update; frame_id: world W
SubmapPose[] submaps  # every submap
