# canopy_msgs/msg/MissionStatus: progress and outcome of a mission.
# Generated from idl/canopy_msgs/msg/MissionStatus.idl by idl/codegen/idl_codegen.py.

std_msgs/Header header  # stamp: status time; frame_id: world W
uint8 state  # 0 running, 1 completed, 2 failed
uint32 goals_reached  # goals reached so far
uint32 goals_total  # goals in the mission
geometry_msgs/Point current_goal  # in W [m]
string message  # why it completed or failed, for people
