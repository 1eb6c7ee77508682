# canopy_msgs/msg/Trajectory: a reference trajectory from the planner (or deformed by anchoring).
# Generated from idl/canopy_msgs/msg/Trajectory.idl by idl/codegen/idl_codegen.py.

std_msgs/Header header  # stamp: t = 0 of the states; frame_id: world W
uint64 plan_id  # increases with every new plan
TrajectoryState[] states  # increasing t
uint64[] keyframes  # K: keyframes whose submaps it was checked in; empty: any
