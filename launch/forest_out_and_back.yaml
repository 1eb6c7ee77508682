# Out and back (the paper's Table I): out, back to the start, out again. Returning
# closes a loop; the drifting estimate jumps, and the anchoring strategy decides whether
# the rest of the flight stays safe. Paper scale: distance_m 80 (tools/experiment anchoring).
#   tools/fly launch/forest_out_and_back.yaml --set anchor... (swap anchor.* by its type: line)
graph: forest_out_and_back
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
    type: mission.out_and_back
    process: autonomy
    params: {distance_m: 40, legs: 3, spacing_m: 20, altitude_m: 1.5, goal_timeout_s: 90, on_timeout: fail}
    inputs: {odometry: /estimator/odometry, sim_status: /sim/status}
    outputs: {goal: /mission/goal, status: /mission/status}
