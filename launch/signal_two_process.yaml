# The signal demo split over two processes: the source in one, the filter and the
# recorder in the other; /signal/raw crosses between them over DDS (localhost only).
#   build/bin/canopy launch launch/signal_two_process.yaml   # two processes
#   build/bin/canopy run launch/signal_two_process.yaml      # the same graph in one
graph: signal_two_process
clock: system
executor: threaded
dds:
  discovery: localhost
  export: [/signal/smooth]     # also visible to `canopy topic` / ROS 2 tools
  qos:
    /signal/raw: {reliability: reliable, depth: 50}

components:
  source:
    type: example.signal
    process: source
    params_file: signal_source.yaml
    params: {rate_hz: 50.0}
    outputs: {out: /signal/raw}

  smoother:
    type: example.moving_average
    process: filter
    params: {window: 10}
    inputs: {in: /signal/raw}
    outputs: {out: /signal/smooth}

  recorder:
    type: example.recorder
    process: filter
    params: {path: "-"}
    inputs: {in: /signal/smooth}
