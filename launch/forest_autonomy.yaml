# The autonomy stack of the forest missions, included by forest_*.yaml (which add the
# simulator and a mission): stereo depth, the drifting stand-in estimator, keyframe-
# anchored submaps, Informed RRT* over them, elastic trajectory anchoring, linear MPC,
# and the flight recorder that writes what evaluation reads. The camera comes from the
# simulator's rig (configs/rigs/forest_stereo.yaml): intrinsics with the images, mounts
# on /tf_static.
# Swap a stage by changing one `type:` line (e.g. estimator.truth, depth.truth with
# `inputs: {truth: /sim/depth}`, anchor.rigid, anchor.none, control.geometric).
components:
  depth:
    type: depth.sgbm
    process: autonomy
    # WLS fills the textureless sky and far background: plain SGBM leaves them NaN, so the
    # free space above the ground is never observed and the planner finds no way out.
    params: {num_disparities: 32, block_size: 5, wls: true, max_depth_m: 6.5, frame_stride: 3}   # 5 Hz, like the paper's network
    inputs: {stereo: /cam/stereo}
    outputs: {depth: /depth}

  estimator:
    type: estimator.drift      # the honest stand-in until estimator.vislam: truth + seeded drift + loop closures
    process: autonomy
    params: {drift_fraction: 0.01, seed: 1}
    inputs: {truth: /sim/truth, frames: /cam/stereo, tf_static: /tf_static}
    outputs: {odometry: /estimator/odometry, update: /estimator/update}

  submapper:
    type: submapper.octomap
    process: autonomy
    # Snapshots at the default 2 Hz: at 3 m/s the vehicle uses up 3 m of its 6.5 m of seen
    # free space per second, and the planner sees new free space only when it is published.
    params: {pixel_stride: 3, export_mesh: results/latest/map.ply}
    inputs: {depth: /depth, update: /estimator/update, tf_static: /tf_static}
    outputs: {submaps: /map/submaps, poses: /map/submap_poses, status: /map/status}

  planner:
    type: planner.ompl
    process: autonomy
    params: {iterations: 2000, seed: 1}
    inputs: {goal: /mission/goal, odometry: /estimator/odometry, update: /estimator/update,
             submaps: /map/submaps, submap_poses: /map/submap_poses, anchored: /anchor/trajectory}
    outputs: {trajectory: /planner/trajectory, path: /planner/path, status: /planner/status}

  anchor:
    type: anchor.elastic       # anchor.rigid | anchor.none: the strategies of the paper's Table I
    process: autonomy
    inputs: {trajectory: /planner/trajectory, update: /estimator/update, odometry: /estimator/odometry}
    outputs: {reference: /control/reference, anchored: /anchor/trajectory, path: /anchor/path}

  controller:
    type: mpc.linear
    process: autonomy
    inputs: {reference: /control/reference}
    outputs: {command: /control/command}

  recorder:
    type: recorder.flight
    process: autonomy
    params: {directory: results/latest}
    inputs: {truth: /sim/truth, estimate: /estimator/odometry, update: /estimator/update,
             reference: /control/reference, mission: /mission/status, sim_status: /sim/status,
             map_status: /map/status, planner_status: /planner/status}
