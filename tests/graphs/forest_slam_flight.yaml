# launch/forest_out_and_back.yaml flown on estimator.vislam in mode slam, with depth.truth
# so that the estimator is the part under test: the second outbound leg revisits the
# first and closes loops, which move submaps and deform the anchored trajectory. The
# including test shortens the legs with --set.
extends:
  file: ../../launch/forest_out_and_back.yaml
  except: [sim, estimator, depth]
components:
  sim:
    type: sim.forest
    process: sim
    owns_clock: true
    params: {duration_s: 400, forest.seed: 1, forest.trees_per_hectare: 378, seed: 1,
             rig: configs/rigs/forest_stereo.yaml, export_dir: results/latest}
    inputs: {command: /control/command}
    outputs: {stereo: /cam/stereo, truth: /sim/truth, depth: /sim/depth, status: /sim/status,
              tf_static: /tf_static, imu: /imu}
  estimator:
    type: estimator.vislam
    process: autonomy
    params: {mode: slam, initial_position: [0, 0, 1.5], optimisation.max_time_s: 0}
    inputs: {stereo: /cam/stereo, imu: /imu, tf_static: /tf_static}
    outputs: {odometry: /estimator/odometry, update: /estimator/update}
  depth:
    type: depth.truth
    process: autonomy
    params: {max_depth_m: 6.5, frame_stride: 3}
    inputs: {truth: /sim/depth}
    outputs: {depth: /depth}
