# canopy_msgs/msg/Submap: one occupancy submap, expressed in its anchor keyframe's frame K.
# Generated from idl/canopy_msgs/msg/Submap.idl by idl/codegen/idl_codegen.py.

std_msgs/Header header  # stamp: last integration; frame_id: world W
uint64 id  # submap id
uint64 anchor_state_id  # keyframe state id the submap is anchored to (K)
geometry_msgs/Pose pose  # T_WK: current pose of K in W [m, quaternion]
uint32 version  # increases whenever the map content changes
bool frozen  # true once no more depth is integrated
octomap_msgs/Octomap octomap  # occupancy in K (octomap_msgs binary or full tree); `map` is an IDL keyword
