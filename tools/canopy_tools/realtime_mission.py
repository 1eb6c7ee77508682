"""The default mission on the wall clock (launch/forest_mission_realtime.yaml: threaded,
real time, the estimator's optimisation bounded by its wall-clock budget), flown RUNS times
in one process: how many complete, how often the controller found the odometry stale, and
collisions. Prints {"bench":"realtime_mission","processes":1,...}; the flights are kept in
build/bench-realtime-mission/. Meaningful only while nothing else runs on the machine.
"""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.realpath(__file__))))

from canopy_tools import ROOT  # noqa: E402
from canopy_tools.fly import fly  # noqa: E402

GRAPH = os.path.join(ROOT, "launch", "forest_mission_realtime.yaml")
RUNS = 3
STALE = "odometry is stale"  # the controller's warning (controller.mpc) when it hovers for want of it


def flight(out):
    """The run's outcome from its metrics.json and run.log; None when it left no metrics."""
    metrics_path = os.path.join(out, "metrics.json")
    if not os.path.isfile(metrics_path):
        return None
    with open(metrics_path) as f:
        m = json.load(f)
    with open(os.path.join(out, "run.log"), errors="replace") as f:
        stale = sum(STALE in line for line in f)
    return {"completed": m["mission"]["completed"], "collisions": m["mission"]["collisions"],
            "stale_odometry": stale, "goals": m["mission"].get("message"),
            "real_time_factor": m["real_time_factor"], "ate_m": m["ate"]["rmse_m"],
            "loops": m["loops"]["closed"], "core_s_per_s": m["autonomy_cpu"]["core_s_per_s"]}


def main():
    runs = []
    for k in range(1, RUNS + 1):
        out = os.path.join(ROOT, "build", "bench-realtime-mission", f"run{k}")
        status = fly(GRAPH, out=out, mesh=False, plots=False)
        outcome = flight(out)
        if outcome is None:
            print(f"realtime_mission: run {k} left no metrics (status {status}); see {out}/run.log", file=sys.stderr)
            outcome = {"completed": False, "collisions": 0, "stale_odometry": 0, "failed": f"status {status}"}
        runs.append(outcome)
    print(json.dumps({"bench": "realtime_mission", "graph": "forest_mission_realtime", "processes": 1,
                      "runs": len(runs), "completed": sum(r["completed"] for r in runs),
                      "stale_odometry": sum(r["stale_odometry"] for r in runs),
                      "collisions": sum(r["collisions"] for r in runs), "per_run": runs}), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
