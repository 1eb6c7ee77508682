# The forest mission as two processes on one machine: the simulator in one, the whole
# autonomy stack in the other, connected over DDS (localhost only), on the wall clock in
# real time — as the stack would run beside a real vehicle. Not repeatable bit for bit:
# frames that arrive while a stage is busy are dropped, as on a drone.
#   build/bin/canopy launch launch/forest_two_process.yaml
graph: forest_two_process
clock: system
executor: threaded
stop_timeout_s: 120            # the map mesh is written at stop
dds:
  discovery: localhost
  export: [/planner/path, /mission/status]
  qos:
    /cam/stereo: {reliability: best_effort, depth: 2}
    /sim/truth: {reliability: reliable, depth: 100}
include: forest_autonomy.yaml

components:
  sim:
    type: sim.forest
    process: sim
    params: {duration_s: 400, forest.seed: 1, forest.trees_per_hectare: 378, seed: 1,
             rig: configs/rigs/forest_stereo.yaml, export_dir: results/latest}
    inputs: {command: /control/command}
    outputs: {stereo: /cam/stereo, truth: /sim/truth, depth: /sim/depth, status: /sim/status, tf_static: /tf_static}

  mission:
    type: mission.lawnmower
    process: autonomy
    params: {length_m: 30, width_m: 20, lane_spacing_m: 10, altitude_m: 1.5, goal_timeout_s: 90}
    inputs: {odometry: /estimator/odometry, sim_status: /sim/status}
    outputs: {goal: /mission/goal, status: /mission/status}
