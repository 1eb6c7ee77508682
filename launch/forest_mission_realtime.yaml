# The default mission (forest_mission.yaml) on the wall clock: every component on its
# own thread (executor: threaded), the simulator paced at real time, the estimator's
# optimisation bounded by its wall-clock budget instead of its iterations — as the stack
# would fly beside a real vehicle. Not repeatable bit for bit: frames that come while a
# stage is busy are dropped, as on a drone. tools/bench realtime_mission flies it 3 times.
#   build/bin/canopy run launch/forest_mission_realtime.yaml
extends: {file: forest_mission.yaml, except: [estimator]}
graph: forest_mission_realtime
executor: threaded
realtime_factor: 1

components:
  estimator:
    type: estimator.vislam
    process: autonomy
    params: {mode: slam, initial_position: [0, 0, 1.5], optimisation.max_time_s: 0.04}
    inputs: {stereo: /cam/stereo, imu: /imu, tf_static: /tf_static}
    outputs: {odometry: /estimator/odometry, update: /estimator/update}
