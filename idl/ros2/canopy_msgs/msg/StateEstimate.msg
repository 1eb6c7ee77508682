# canopy_msgs/msg/StateEstimate: one estimator state (a frame or keyframe) as last optimised.
# Generated from idl/canopy_msgs/msg/StateEstimate.idl by idl/codegen/idl_codegen.py.

uint64 id  # unique, increasing state id (stable over re-estimation)
builtin_interfaces/Time stamp  # time of the state's frame
geometry_msgs/Pose pose  # T_WS: position [m] and orientation q_WS of body S in world W
geometry_msgs/Vector3 velocity  # v_W: velocity of S in W [m/s]
geometry_msgs/Vector3 gyro_bias  # gyroscope bias in S [rad/s]
geometry_msgs/Vector3 accel_bias  # accelerometer bias in S [m/s^2]
bool keyframe  # true when the state is a keyframe
