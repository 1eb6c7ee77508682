# The default forest mission (tools/demo): a short lawnmower (3 lanes of 30 m, 10 m
# apart) through a simulated forest of 378 trees/ha, flown by the whole stack of
# forest_autonomy.yaml. Lockstep and seeded: the same run gives the same bytes.
#   build/bin/canopy run launch/forest_mission.yaml     (files in results/latest/)
#   tools/demo                                          (+ metrics, plots, report)
graph: forest_mission
clock: sim
executor: lockstep
realtime_factor: 0
stop_timeout_s: 120            # the map mesh is written at stop
dds:
  export: [/planner/path, /mission/status, /sim/truth]   # visible to `canopy topic` and ROS 2 tools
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
    type: mission.lawnmower
    process: autonomy
    params: {length_m: 30, width_m: 20, lane_spacing_m: 10, altitude_m: 1.5, goal_timeout_s: 90,
             pass_radius_m: 3}      # lane ends are flown through (the last goal: within 1 m)
    inputs: {odometry: /estimator/odometry, sim_status: /sim/status}
    outputs: {goal: /mission/goal, status: /mission/status}
