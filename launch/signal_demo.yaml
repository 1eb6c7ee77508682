# The framework demo: a seeded noisy sine (which owns the sim clock) smoothed by a
# moving average and recorded to CSV, in lockstep: the same seed gives the same bytes.
#   build/bin/canopy run launch/signal_demo.yaml --set recorder.path=out.csv
graph: signal_demo
clock: sim
executor: lockstep
realtime_factor: 0          # as fast as possible
on_error: stop

components:
  source:
    type: example.signal
    owns_clock: true
    params_file: signal_source.yaml
    params:
      duration_s: 5.0
    outputs: {out: /signal/raw}

  smoother:
    type: example.moving_average
    params: {window: 10}
    inputs: {in: /signal/raw}
    outputs: {out: /signal/smooth}

  recorder:
    type: example.recorder
    params: {path: "-"}
    inputs: {in: /signal/smooth}
