# Parameters of the demo's example.signal source.
amplitude: 2.0
frequency_hz: 0.5
noise_stddev: 0.2
seed: 42
rate_hz: 200.0
