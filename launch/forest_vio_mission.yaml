# The default forest mission (forest_mission.yaml) on estimator.vislam in mode vio:
# visual-inertial odometry without loop closure, the paper's VIO rows.
#   tools/fly launch/forest_vio_mission.yaml
graph: forest_vio_mission
extends:
  file: forest_mission.yaml
  except: [estimator]
components:
  estimator:
    type: estimator.vislam     # intrinsics from the frames, camera 1's mount from /tf_static
    process: autonomy
    params: {mode: vio, initial_position: [0, 0, 1.5], optimisation.max_time_s: 0}
    inputs: {stereo: /cam/stereo, imu: /imu, tf_static: /tf_static}
    outputs: {odometry: /estimator/odometry, update: /estimator/update}
