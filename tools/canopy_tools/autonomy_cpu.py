"""The autonomy's CPU budget on the default mission with estimator.vislam in the loop
(launch/forest_vio_mission.yaml, lockstep, seeded): core-seconds of the autonomy's
instances per simulated second (report.autonomy_cpu), the lockstep real-time factor and
the mean stage times, with depth at the graph's 5 Hz and at the camera's full 15 Hz.
Prints one JSON line per flight ({"bench":"autonomy_cpu",...}); the flights are kept in
build/bench-autonomy-cpu/.
"""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.realpath(__file__))))

from canopy_tools import ROOT  # noqa: E402
from canopy_tools.experiment import simulator_rig  # noqa: E402
from canopy_tools.fly import fly  # noqa: E402

GRAPH = os.path.join(ROOT, "launch", "forest_vio_mission.yaml")
DEPTH_STRIDES = (3, 1)  # 5 Hz (the graph's), 15 Hz


def main():
    rate_hz = float(simulator_rig(GRAPH)["stereo"]["rate_hz"])
    for stride in DEPTH_STRIDES:
        out = os.path.join(ROOT, "build", "bench-autonomy-cpu", f"depth-stride-{stride}")
        status = fly(GRAPH, out=out, mesh=False, plots=False, sets=[f"depth.frame_stride={stride}"])
        metrics_path = os.path.join(out, "metrics.json")
        if status != 0 or not os.path.isfile(metrics_path):
            print(f"autonomy_cpu: the flight with depth.frame_stride={stride} failed (status {status}); see {out}",
                  file=sys.stderr)
            return 1
        with open(metrics_path) as f:
            m = json.load(f)
        print(json.dumps({"bench": "autonomy_cpu", "graph": "forest_mission", "estimator": "estimator.vislam",
                          "depth_hz": rate_hz / stride, "core_s_per_s": m["autonomy_cpu"]["core_s_per_s"],
                          "rtf_lockstep": m["real_time_factor"], "instances": m["autonomy_cpu"]["instances"],
                          "stages_ms": m["timing_ms"], "completed": m["mission"]["completed"],
                          "collisions": m["mission"]["collisions"]}), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
