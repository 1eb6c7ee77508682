# The simulated forest with the honest stand-ins for perception: ground-truth depth
# (with a z² noise model) and the drift estimator (ground truth + seeded drift and
# simulated loop closures). The drone hovers until a controller commands it.
#   build/bin/canopy run launch/sim_reference.yaml
graph: sim_reference
clock: sim
executor: lockstep
realtime_factor: 0
dds:
  export: [/estimator/odometry, /sim/truth]   # visible to `canopy topic` and ROS 2 tools

components:
  sim:
    type: sim.forest
    owns_clock: true
    params: {duration_s: 5.0, forest.seed: 1, rig: configs/rigs/forest_stereo.yaml}
    inputs: {command: /control/command}
    outputs: {stereo: /cam/stereo, imu: /imu, truth: /sim/truth, depth: /sim/depth, status: /sim/status, tf_static: /tf_static,
              clock: /clock, trees: /sim/trees}

  depth:
    type: depth.truth
    params: {stddev_per_m2: 0.005, max_depth_m: 6.5}
    inputs: {truth: /sim/depth}
    outputs: {depth: /depth}

  estimator:
    type: estimator.drift
    params: {drift_fraction: 0.01}
    inputs: {truth: /sim/truth, frames: /cam/stereo, tf_static: /tf_static}
    outputs: {odometry: /estimator/odometry, update: /estimator/update}
