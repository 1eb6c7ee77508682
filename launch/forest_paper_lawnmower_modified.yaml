# The paper's modified lawnmower at the paper's scale (Table II: 2363.64 m on average):
# 11 lanes of 116 m, 11 m apart, and after each lane from the second on back over the
# middle of the previous one (loop closures), over 116 m × 110 m of a 256 m forest of
# 378 trees/ha (the start is the first lane's start), 2.43 km in all, mapped at 10 cm on
# estimator.vislam in mode slam. Not finished today: the odometry's height drifts about
# 1 % of the distance flown, and after 200–250 s of flight the drone is above the trunks.
#   tools/fly launch/forest_paper_lawnmower_modified.yaml
graph: forest_paper_lawnmower_modified
extends:
  file: forest_mission.yaml
  except: [sim, mission]
components:
  sim:
    type: sim.forest
    process: sim
    owns_clock: true
    params: {duration_s: 3000, forest.seed: 1, forest.trees_per_hectare: 378, forest.size_m: 256, seed: 1,
             rig: configs/rigs/forest_stereo.yaml, export_dir: results/latest}
    inputs: {command: /control/command}
    outputs: {stereo: /cam/stereo, imu: /imu, truth: /sim/truth, depth: /sim/depth, status: /sim/status,
              tf_static: /tf_static}
  mission:
    type: mission.lawnmower_modified
    process: autonomy
    params: {length_m: 116, width_m: 110, lane_spacing_m: 11, altitude_m: 1.5, goal_timeout_s: 240}
    inputs: {odometry: /estimator/odometry, sim_status: /sim/status}
    outputs: {goal: /mission/goal, status: /mission/status}
