"""Sets up, builds and flies Canopy's default mission (launch/forest_mission.yaml: the
paper's modified lawnmower, short, through a simulated forest of 378 trees/ha, on
visual-inertial SLAM, lockstep and seeded) with the whole stack, then evaluates it:

    tools/demo [tools/fly's options]

Results go to results/forest_mission-<time>/: metrics.json, report.html, plots,
trajectories (TUM), the world and the map.
"""
import datetime
import json
import os
import subprocess
import sys

from canopy_tools import ROOT, fly


def main(argv):
    subprocess.run([os.path.join(ROOT, "tools", "build")], check=True)
    stamp = datetime.datetime.now().strftime("%Y%m%d-%H%M%S")
    out = os.path.join(ROOT, "results", f"forest_mission-{stamp}")
    status = fly.main([os.path.join(ROOT, "launch", "forest_mission.yaml"), "--out", out] + list(argv))
    try:
        with open(os.path.join(out, "metrics.json")) as f:
            m = json.load(f)
        print(f"tools/demo: mission completed: {str(m['mission']['completed']).lower()}, "
              f"{m['mission']['goals_reached']}/{m['mission']['goals_total']} goals, "
              f"{m['mission']['collisions']} collisions, {m['distance_m']:.0f} m, "
              f"{m['loops']['closed']} loops closed ({m['loops']['false']} false), ATE {m['ate']['rmse_m']:.3f} m "
              f"(keyframes as finally estimated: {m['ate'].get('keyframes_rmse_m') or float('nan'):.3f} m), "
              f"map RMSE {m['map'].get('rmse_m', float('nan')):.3f} m")
    except (OSError, KeyError, json.JSONDecodeError) as e:
        print(f"tools/demo: no metrics to summarise ({e})", file=sys.stderr)
    print(f"tools/demo: open {out}/report.html")
    return status
