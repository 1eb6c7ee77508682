# The plain lawnmower of the paper's Table II: 3 lanes of 30 m, 10 m apart, each flown
# once (the forward camera never sees a place again from the same side, so no loop
# closes: SLAM flies it as VIO does). Otherwise as forest_mission.yaml.
#   tools/fly launch/forest_lawnmower.yaml
graph: forest_lawnmower
extends:
  file: forest_mission.yaml
  except: [mission]
components:
  mission:
    type: mission.lawnmower
    process: autonomy
    params: {length_m: 30, width_m: 20, lane_spacing_m: 10, altitude_m: 1.5, goal_timeout_s: 90,
             pass_radius_m: 3}      # lane ends are flown through (the last goal: within 1 m)
    inputs: {odometry: /estimator/odometry, sim_status: /sim/status}
    outputs: {goal: /mission/goal, status: /mission/status}
