# The default mission (forest_mission.yaml) on the wall clock: every component on its
# own thread (executor: threaded), the system clock, the estimator's optimisation bounded
# by its wall-clock budget instead of its iterations — as the stack would fly beside a
# real vehicle. Not repeatable bit for bit: frames that come while a stage is busy are
# dropped, as on a drone. In one process or as two (simulator; autonomy) over DDS on
# localhost; tools/bench realtime_mission flies it 3 times each way.
#   build/bin/canopy run launch/forest_mission_realtime.yaml      (one process)
#   build/bin/canopy launch launch/forest_mission_realtime.yaml   (two)
extends: {file: forest_mission.yaml, except: [sim, estimator]}
graph: forest_mission_realtime
clock: system
executor: threaded
dds:
  export: [/planner/path, /mission/status, /sim/truth]
  qos:
    /cam/stereo: {reliability: best_effort, depth: 2}
    /sim/truth: {reliability: reliable, depth: 100}

components:
  sim:
    type: sim.forest
    process: sim
    params: {duration_s: 400, forest.seed: 1, forest.trees_per_hectare: 378, seed: 1,
             rig: configs/rigs/forest_stereo.yaml, export_dir: results/latest}
    inputs: {command: /control/command}
    outputs: {stereo: /cam/stereo, imu: /imu, truth: /sim/truth, depth: /sim/depth, status: /sim/status,
              tf_static: /tf_static}

  estimator:
    type: estimator.vislam
    process: autonomy
    params: {mode: slam, initial_position: [0, 0, 1.5], optimisation.max_time_s: 0.04}
    inputs: {stereo: /cam/stereo, imu: /imu, tf_static: /tf_static}
    outputs: {odometry: /estimator/odometry, update: /estimator/update}
