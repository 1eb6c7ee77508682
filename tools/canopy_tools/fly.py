"""Flies one mission graph and evaluates it:

    tools/fly GRAPH [--out DIR] [--name NAME] [--no-mesh] [--no-plots] [--set INSTANCE.PARAM=VALUE]...

writes DIR (default results/<name>-<time>/): run.log, stats.json, flight.json,
truth/estimate/reference.tum, trees.csv, world.ply, map.ply, then the report's
metrics.json, plots and report.html. The graph needs the instances `sim` (sim.forest),
`submapper` and `recorder` (recorder.flight), as launch/forest_*.yaml have. The graph's
relative paths (e.g. its rig file, configs/rigs/) start at the repository's root,
wherever this is called from. Prints progress lines while it flies; exits with the
run's status.
"""
import argparse
import datetime
import os
import re
import subprocess
import sys

from canopy_tools import BIN, ROOT, report

PROGRESS = re.compile(r"recorder: flown|mission: |error|contact")


def fly(graph, out=None, name=None, mesh=True, plots=True, sets=(), echo=sys.stderr):
    """Runs `graph` with `sets` (INSTANCE.PARAM=VALUE) into the folder `out` and evaluates
    it; progress lines and messages go to `echo`. Returns the run's exit status (1 when it
    left no statistics to evaluate)."""
    graph = os.path.realpath(graph)
    name = name or os.path.splitext(os.path.basename(graph))[0]
    stamp = datetime.datetime.now().strftime("%Y%m%d-%H%M%S")
    out = os.path.abspath(out or os.path.join(ROOT, "results", f"{name}-{stamp}"))
    os.makedirs(out, exist_ok=True)
    mesh_file = os.path.join(out, "map.ply") if mesh else "''"
    args = [os.path.join(BIN, "canopy"), "run", graph, "--set", f"recorder.directory={out}", "--set",
            f"sim.export_dir={out}", "--set", f"submapper.export_mesh={mesh_file}"]
    for s in sets:
        args += ["--set", s]
    args += ["--stats-json", os.path.join(out, "stats.json")]
    with open(os.path.join(out, "run.log"), "w") as log:
        process = subprocess.Popen(args, cwd=ROOT, stdout=None if echo is sys.stderr else echo,
                                   stderr=subprocess.PIPE, text=True, errors="replace")
        for line in process.stderr:
            log.write(line)
            if PROGRESS.search(line):
                echo.write(line)
                echo.flush()
        status = process.wait()
    if not all(os.path.isfile(os.path.join(out, f)) for f in ("stats.json", "flight.json")):
        echo.write(f"tools/fly: the run ended without its statistics (exit {status}); see {out}/run.log\n")
        return status or 1
    report.evaluate(out, mesh=mesh, plots=plots)
    echo.write(f"tools/fly: {out}\n")
    return status


def main(argv):
    parser = argparse.ArgumentParser(prog="tools/fly", description=__doc__.split("\n")[0])
    parser.add_argument("graph", help="the mission graph (YAML)")
    parser.add_argument("--out", help="results folder (default results/<name>-<time>/)")
    parser.add_argument("--name", help="name of the default results folder (default: the graph's)")
    parser.add_argument("--no-mesh", action="store_true", help="write no map mesh, skip the map's evaluation")
    parser.add_argument("--no-plots", action="store_true", help="skip the plots and report.html")
    parser.add_argument("--set", action="append", default=[], metavar="INSTANCE.PARAM=VALUE",
                        help="override a parameter, repeatable")
    args = parser.parse_args(argv)
    return fly(args.graph, args.out, args.name, mesh=not args.no_mesh, plots=not args.no_plots, sets=args.set)
