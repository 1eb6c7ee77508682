# Autonomous flight over forest_mapping.yaml: planner.ompl over the submaps, mpc.linear
# flying its trajectory. The including test adds the mission (goals on /mission/goal).
include: forest_mapping.yaml
components:
  planner:
    type: planner.ompl
    inputs: {goal: /mission/goal, odometry: /estimator/odometry, update: /estimator/update,
             submaps: /map/submaps, submap_poses: /map/submap_poses}
    outputs: {trajectory: /planner/trajectory, status: /planner/status}
  controller:
    type: mpc.linear
    inputs: {odometry: /estimator/odometry, trajectory: /planner/trajectory}
    outputs: {command: /control/command}
