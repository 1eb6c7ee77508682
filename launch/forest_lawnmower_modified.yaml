# The modified lawnmower of the paper's Table II: after each lane the vehicle flies
# back over the middle of the previous one, so the estimator closes loops and the
# submaps are corrected. Otherwise as forest_mission.yaml.
#   tools/fly launch/forest_lawnmower_modified.yaml
graph: forest_lawnmower_modified
clock: sim
executor: lockstep
realtime_factor: 0
stop_timeout_s: 120            # the map mesh is written at stop
dds:
  export: [/planner/path, /mission/status, /sim/truth]
include: forest_autonomy.yaml

components:
  sim:
    type: sim.forest
    process: sim
    owns_clock: true
    params: {duration_s: 400, forest.seed: 1, forest.trees_per_hectare: 378, seed: 1,
             rig: configs/rigs/forest_stereo.yaml, export_dir: results/latest}
    inputs: {command: /control/command}
    outputs: {stereo: /cam/stereo, truth: /sim/truth, depth: /sim/depth, status: /sim/status, tf_static: /tf_static}

  mission:
    type: mission.lawnmower_modified
    process: autonomy
    params: {length_m: 30, width_m: 20, lane_spacing_m: 10, altitude_m: 1.5, goal_timeout_s: 90}
    inputs: {odometry: /estimator/odometry, sim_status: /sim/status}
    outputs: {goal: /mission/goal, status: /mission/status}
