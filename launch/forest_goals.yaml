# Closed loop through the simulated forest with the honest stand-ins for perception
# (ground-truth estimator and depth): submaps, planning over them, trajectory anchoring,
# linear MPC, and a mission of goals. Deterministic (lockstep, seeded, iteration-limited planning).
#   build/bin/canopy run launch/forest_goals.yaml
graph: forest_goals
clock: sim
executor: lockstep
realtime_factor: 0
dds:
  export: [/planner/path, /mission/status, /sim/truth]   # visible to `canopy topic` and ROS 2 tools

components:
  sim:
    type: sim.forest
    owns_clock: true
    params: {duration_s: 200, forest.seed: 1, rig: configs/rigs/forest_stereo.yaml}
    inputs: {command: /control/command}
    outputs: {stereo: /cam/stereo, truth: /sim/truth, depth: /sim/depth, status: /sim/status, tf_static: /tf_static}

  depth:
    type: depth.truth
    params: {max_depth_m: 6.5, frame_stride: 3}   # 5 Hz, like the paper's depth network (217 ms per frame)
    inputs: {truth: /sim/depth}
    outputs: {depth: /depth}

  estimator:
    type: estimator.truth
    inputs: {truth: /sim/truth, frames: /cam/stereo, tf_static: /tf_static}
    outputs: {odometry: /estimator/odometry, update: /estimator/update}

  submapper:
    type: submapper.octomap
    params: {pixel_stride: 2, publish_rate_hz: 2}
    inputs: {depth: /depth, update: /estimator/update, tf_static: /tf_static}
    outputs: {submaps: /map/submaps, poses: /map/submap_poses}

  planner:
    type: planner.ompl
    params: {iterations: 2000, seed: 1}
    inputs: {goal: /mission/goal, odometry: /estimator/odometry, update: /estimator/update,
             submaps: /map/submaps, submap_poses: /map/submap_poses, anchored: /anchor/trajectory}
    outputs: {trajectory: /planner/trajectory, path: /planner/path, status: /planner/status}

  anchor:
    type: anchor.elastic     # anchor.rigid | anchor.none: the strategies of the paper's Table I
    inputs: {trajectory: /planner/trajectory, update: /estimator/update, odometry: /estimator/odometry}
    outputs: {reference: /control/reference, anchored: /anchor/trajectory, path: /anchor/path}

  controller:
    type: mpc.linear
    inputs: {reference: /control/reference}
    outputs: {command: /control/command}

  mission:
    type: mission.waypoints
    params: {waypoints: [30, 5, 1.5, 55, -10, 1.5, 30, -30, 1.5, 0, -15, 1.5, 0, 0, 1.5], goal_timeout_s: 60}
    inputs: {odometry: /estimator/odometry, sim_status: /sim/status}
    outputs: {goal: /mission/goal, status: /mission/status}
