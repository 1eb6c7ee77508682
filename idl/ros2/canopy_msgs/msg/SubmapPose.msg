# canopy_msgs/msg/SubmapPose: where one submap currently is.
# Generated from idl/canopy_msgs/msg/SubmapPose.idl by idl/codegen/idl_codegen.py.

uint64 id  # submap id
uint64 anchor_state_id  # keyframe state id (K)
geometry_msgs/Pose pose  # T_WK [m, quaternion]
uint32 version  # content version of the submap
