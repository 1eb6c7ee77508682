"""Runs the benchmarks and collects their JSON lines into build/bench.jsonl:

    tools/bench            all benchmarks
    tools/bench NAME...    only these (see BENCHES)

closed_loop flies 10 seeded missions (about half an hour on 2 cores); vio a 200 m flight
(3 min); autonomy_cpu the default mission on estimator.vislam twice (depth at 5 and 15 Hz,
a few minutes each); realtime_mission the default mission on the wall clock 3 times in one
process and 3 times as two (about 10 minutes; alone, as it measures whether the stack keeps
up); slam_mission the default mission (the modified lawnmower) on SLAM and on VIO, seed 1
(about 4 minutes); anchoring_missions the anchoring experiment with 4 seeds at 80 m (12
flights, about 25 minutes).
"""
import os
import subprocess
import sys

from canopy_tools import BIN, ROOT

BENCHES = {
    "transport": [os.path.join(BIN, "canopy"), "bench", "transport"],
    "sim": [os.path.join(BIN, "sim_bench")],
    "tracking": [os.path.join(BIN, "tracking_bench")],
    "submapper": [os.path.join(BIN, "submapper_bench")],
    "planner": [os.path.join(BIN, "planner_bench")],
    "anchoring": [os.path.join(BIN, "anchor_bench")],
    "depth": [os.path.join(BIN, "depth_bench")],
    "vio": [os.path.join(BIN, "vio_bench")],
    "slam": [os.path.join(BIN, "slam_bench")],
    "pose_graph": [os.path.join(BIN, "pose_graph_bench")],
    "closed_loop": [os.path.join(BIN, "closed_loop_bench")],
    "autonomy_cpu": [sys.executable, os.path.join(ROOT, "tools", "canopy_tools", "autonomy_cpu.py")],
    "realtime_mission": [sys.executable, os.path.join(ROOT, "tools", "canopy_tools", "realtime_mission.py")],
    "slam_mission": [os.path.join(ROOT, "tools", "experiment"), "mapping", "--rows", "vio,slam", "--missions",
                     "lawnmower_modified", "--seeds", "1", "--jobs", "2", "--bench", "--out",
                     os.path.join(ROOT, "build", "bench-slam-mission")],
    "anchoring_missions": [os.path.join(ROOT, "tools", "experiment"), "anchoring", "--seeds", "4", "--distance",
                           "80", "--jobs", "2", "--bench", "--out",
                           os.path.join(ROOT, "build", "bench-anchoring-missions")],
}


def main(argv):
    unknown = [name for name in argv if name not in BENCHES]
    if unknown:
        print(f"tools/bench: unknown benchmark '{unknown[0]}'; available: {' '.join(BENCHES)}", file=sys.stderr)
        return 2
    subprocess.run([os.path.join(ROOT, "tools", "build")], check=True)
    out = os.path.join(ROOT, "build", "bench.jsonl")
    with open(out, "w") as jsonl:
        for name in argv or list(BENCHES):
            print(f"tools/bench: {name}", file=sys.stderr)
            run = subprocess.run(BENCHES[name], stdout=subprocess.PIPE, text=True)
            for line in run.stdout.splitlines():
                if '"bench"' in line:
                    print(line)
                    jsonl.write(line + "\n")
            jsonl.flush()
            if run.returncode != 0:
                print(f"tools/bench: {name} exited with {run.returncode}", file=sys.stderr)
                return run.returncode
    print(f"tools/bench: wrote {out}", file=sys.stderr)
    return 0
