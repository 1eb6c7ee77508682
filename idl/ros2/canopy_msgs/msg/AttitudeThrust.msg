# canopy_msgs/msg/AttitudeThrust: the controller's command to the vehicle's attitude loop.
# Generated from idl/canopy_msgs/msg/AttitudeThrust.idl by idl/codegen/idl_codegen.py.

std_msgs/Header header  # stamp: command time; frame_id: world W
geometry_msgs/Quaternion attitude  # desired q_WS
float64 thrust  # collective thrust along body z [N]
