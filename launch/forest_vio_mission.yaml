# The default forest mission (forest_mission.yaml) flown on estimator.vislam instead of
# the drift stand-in: visual-inertial odometry from the simulator's stereo pair and IMU
# in the loop, as in the paper (without loop closure so far). Lockstep and seeded.
#   tools/fly launch/forest_vio_mission.yaml
graph: forest_vio_mission
clock: sim
executor: lockstep
realtime_factor: 0
stop_timeout_s: 120            # the map mesh is written at stop
dds:
  export: [/planner/path, /mission/status, /sim/truth]
include: [{file: forest_autonomy.yaml, except: [estimator]}]

components:
  sim:
    type: sim.forest
    process: sim
    owns_clock: true
    params: {duration_s: 400, forest.seed: 1, forest.trees_per_hectare: 378, seed: 1,
             rig: configs/rigs/forest_stereo.yaml, export_dir: results/latest}
    inputs: {command: /control/command}
    outputs: {stereo: /cam/stereo, imu: /imu, truth: /sim/truth, depth: /sim/depth, status: /sim/status, tf_static: /tf_static}

  estimator:
    type: estimator.vislam     # intrinsics from the frames, camera 1's mount from /tf_static
    process: autonomy
    # The simulator's start (W is the simulator's world at take-off); in lockstep the
    # optimisation runs its iterations without a wall-clock budget, so runs repeat.
    params: {initial_position: [0, 0, 1.5], optimisation.max_time_s: 0}
    inputs: {stereo: /cam/stereo, imu: /imu, tf_static: /tf_static}
    outputs: {odometry: /estimator/odometry, update: /estimator/update}

  mission:
    type: mission.lawnmower
    process: autonomy
    params: {length_m: 30, width_m: 20, lane_spacing_m: 10, altitude_m: 1.5, goal_timeout_s: 90}
    inputs: {odometry: /estimator/odometry, sim_status: /sim/status}
    outputs: {goal: /mission/goal, status: /mission/status}
