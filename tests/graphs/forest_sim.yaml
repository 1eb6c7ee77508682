# The simulated forest for tests: sim.forest with the small test rig (160×120, f = 95 px)
# owning the clock. Tests include it (or forest_mapping.yaml, forest_flight.yaml), leave
# out with `except` what they define their own way, and set the rest with --set (e.g.
# sim.duration_s). Relative paths start at the repository's root, as in launch/:
# test::run_canopy runs canopy there.
components:
  sim:
    type: sim.forest
    owns_clock: true
    params: {rig: tests/graphs/rigs/small_stereo.yaml}
    inputs: {command: /control/command}
    outputs: {stereo: /cam/stereo, truth: /sim/truth, depth: /sim/depth, status: /sim/status,
              tf_static: /tf_static}
