# The paper's lawnmower at the paper's scale (Table II: 1869.78 m on average): 15 lanes
# of 116 m, 8 m apart, over 116 m × 112 m of a 256 m forest of 378 trees/ha (the start,
# the simulator's origin, is the first lane's start: the lanes cover x 0–116 m, y 0–112 m),
# 1.85 km in all, mapped at 10 cm on estimator.vislam in mode slam. Not finished today:
# the odometry's height drifts about 1 % of the distance flown, and after 200–250 s of
# flight the drone is above the trunks.
#   tools/fly launch/forest_paper_lawnmower.yaml
graph: forest_paper_lawnmower
extends:
  file: forest_lawnmower.yaml
  except: [sim, mission]
components:
  sim:
    type: sim.forest
    process: sim
    owns_clock: true
    params: {duration_s: 2400, forest.seed: 1, forest.trees_per_hectare: 378, forest.size_m: 256, seed: 1,
             rig: configs/rigs/forest_stereo.yaml, export_dir: results/latest}
    inputs: {command: /control/command}
    outputs: {stereo: /cam/stereo, imu: /imu, truth: /sim/truth, depth: /sim/depth, status: /sim/status,
              tf_static: /tf_static}
  mission:
    type: mission.lawnmower
    process: autonomy
    params: {length_m: 116, width_m: 112, lane_spacing_m: 8, altitude_m: 1.5, goal_timeout_s: 240,
             pass_radius_m: 3}
    inputs: {odometry: /estimator/odometry, sim_status: /sim/status}
    outputs: {goal: /mission/goal, status: /mission/status}
