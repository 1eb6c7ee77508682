# The forest mapped from ground truth: forest_sim.yaml, its rendered depth to 6.5 m, the
# true state as the estimate, and OctoMap submaps anchored to its keyframes.
include: forest_sim.yaml
components:
  depth:
    type: depth.truth
    params: {max_depth_m: 6.5}
    inputs: {truth: /sim/depth}
    outputs: {depth: /depth}
  estimator:
    type: estimator.truth
    inputs: {truth: /sim/truth, frames: /cam/stereo, tf_static: /tf_static}
    outputs: {odometry: /estimator/odometry, update: /estimator/update}
  submapper:
    type: submapper.octomap
    inputs: {depth: /depth, update: /estimator/update, tf_static: /tf_static}
    outputs: {submaps: /map/submaps, poses: /map/submap_poses}
