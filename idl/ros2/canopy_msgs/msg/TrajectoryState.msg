# canopy_msgs/msg/TrajectoryState: one sample of a time-parametrised reference trajectory.
# Generated from idl/canopy_msgs/msg/TrajectoryState.idl by idl/codegen/idl_codegen.py.

float64 t  # time since the trajectory's header stamp [s]
geometry_msgs/Point position  # of body S in world W [m]
geometry_msgs/Quaternion orientation  # q_WS (yaw along the direction of travel)
geometry_msgs/Vector3 velocity  # in W [m/s]
geometry_msgs/Vector3 acceleration  # in W [m/s^2]
