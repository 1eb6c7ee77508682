"""The default mission on the wall clock (launch/forest_mission_realtime.yaml: threaded,
the system clock, the estimator's optimisation bounded by its wall-clock budget), flown
RUNS times in one process (canopy run, evaluated as tools/fly does) and RUNS times as two
(canopy launch: simulator; autonomy, over DDS on localhost): how many complete, how often
the controller found the odometry stale, and collisions. Prints one
{"bench":"realtime_mission","processes":1|2,...} line for each; the flights are kept in
build/bench-realtime-mission/. Meaningful only while nothing else runs on the machine.
"""
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.realpath(__file__))))

from canopy_tools import BIN, ROOT  # noqa: E402
from canopy_tools.fly import fly  # noqa: E402

GRAPH = os.path.join(ROOT, "launch", "forest_mission_realtime.yaml")
RUNS = 3
STALE = "odometry is stale"  # the controller's warning (controller.mpc) when it hovers for want of it


def stale_events(log_path):
    with open(log_path, errors="replace") as f:
        return sum(STALE in line for line in f)


def one_process(out):
    """Flies the graph with tools/fly into `out`: the outcome from its metrics.json and
    run.log; None when it left no metrics."""
    fly(GRAPH, out=out, mesh=False, plots=False)
    metrics_path = os.path.join(out, "metrics.json")
    if not os.path.isfile(metrics_path):
        return None
    with open(metrics_path) as f:
        m = json.load(f)
    return {"completed": m["mission"]["completed"], "collisions": m["mission"]["collisions"],
            "stale_odometry": stale_events(os.path.join(out, "run.log")), "goals": m["mission"].get("message"),
            "real_time_factor": m["real_time_factor"], "ate_m": m["ate"]["rmse_m"],
            "loops": m["loops"]["closed"], "core_s_per_s": m["autonomy_cpu"]["core_s_per_s"]}


def two_processes(out):
    """Launches the graph as its two processes into `out`: the outcome from the recorder's
    flight.json and the processes' log; None when it left no flight.json."""
    os.makedirs(out, exist_ok=True)
    log_path = os.path.join(out, "launch.log")
    with open(log_path, "w") as log:
        subprocess.run([os.path.join(BIN, "canopy"), "launch", GRAPH, "--set", f"recorder.directory={out}",
                        "--set", f"sim.export_dir={out}", "--set", "submapper.export_mesh=''"],
                       cwd=ROOT, stdout=log, stderr=subprocess.STDOUT, check=False)
    flight_path = os.path.join(out, "flight.json")
    if not os.path.isfile(flight_path):
        return None
    with open(flight_path) as f:
        flown = json.load(f)
    return {"completed": bool(flown["mission"].get("completed")), "collisions": flown["collisions"],
            "stale_odometry": stale_events(log_path), "goals": flown["mission"].get("message")}


def main():
    for processes, fly_once in ((1, one_process), (2, two_processes)):
        runs = []
        for k in range(1, RUNS + 1):
            out = os.path.join(ROOT, "build", "bench-realtime-mission", f"processes{processes}-run{k}")
            outcome = fly_once(out)
            if outcome is None:
                print(f"realtime_mission: run {k} in {processes} process(es) left no results; see {out}",
                      file=sys.stderr)
                outcome = {"completed": False, "collisions": 0, "stale_odometry": 0, "failed": True}
            runs.append(outcome)
        print(json.dumps({"bench": "realtime_mission", "graph": "forest_mission_realtime", "processes": processes,
                          "runs": len(runs), "completed": sum(r["completed"] for r in runs),
                          "stale_odometry": sum(r["stale_odometry"] for r in runs),
                          "collisions": sum(r["collisions"] for r in runs), "per_run": runs}), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
