# The default forest mission (tools/demo): the paper's modified lawnmower — 3 lanes of
# 30 m, 10 m apart, and after each lane from the second on back over the middle of the
# previous one, so the estimator revisits places and closes loops — through a simulated
# forest of 378 trees/ha, flown by the whole stack of forest_autonomy.yaml on
# estimator.vislam in mode slam (visual-inertial SLAM from the simulator's stereo pair
# and IMU, as in the paper). Lockstep and seeded: the same run gives the same bytes.
# On the drift stand-in instead: drop `estimator` here (forest_autonomy.yaml's is
# estimator.drift) and the simulator's `imu` output; the plain lawnmower:
# forest_lawnmower.yaml.
#   build/bin/canopy run launch/forest_mission.yaml     (files in results/latest/)
#   tools/demo                                          (+ metrics, plots, report)
graph: forest_mission
clock: sim
executor: lockstep
realtime_factor: 0
stop_timeout_s: 120            # the map mesh is written at stop
dds:
  export: [/planner/path, /mission/status, /sim/truth]   # visible to `canopy topic` and ROS 2 tools
include: [{file: forest_autonomy.yaml, except: [estimator]}]

components:
  sim:
    type: sim.forest
    process: sim
    owns_clock: true
    params: {duration_s: 400, forest.seed: 1, forest.trees_per_hectare: 378, seed: 1,
             rig: configs/rigs/forest_stereo.yaml, export_dir: results/latest}
    inputs: {command: /control/command}
    outputs: {stereo: /cam/stereo, imu: /imu, truth: /sim/truth, depth: /sim/depth, status: /sim/status,
              tf_static: /tf_static}

  estimator:
    type: estimator.vislam     # intrinsics from the frames, camera 1's mount from /tf_static
    process: autonomy
    # The simulator's start (W is the simulator's world at take-off); in lockstep the
    # optimisation runs its iterations without a wall-clock budget, so runs repeat.
    params: {mode: slam, initial_position: [0, 0, 1.5], optimisation.max_time_s: 0}
    inputs: {stereo: /cam/stereo, imu: /imu, tf_static: /tf_static}
    outputs: {odometry: /estimator/odometry, update: /estimator/update}

  mission:
    type: mission.lawnmower_modified
    process: autonomy
    params: {length_m: 30, width_m: 20, lane_spacing_m: 10, altitude_m: 1.5, goal_timeout_s: 90}
    inputs: {odometry: /estimator/odometry, sim_status: /sim/status}
    outputs: {goal: /mission/goal, status: /mission/status}
