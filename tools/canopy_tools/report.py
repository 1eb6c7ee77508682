"""Evaluates one flight's folder (written by `tools/fly`): metrics.json, plots, report.html.

    tools/report RUN_DIR [--no-mesh] [--no-plots]

Reads what the run left there — flight.json and the TUM trajectories (recorder.flight),
stats.json (`canopy run --stats-json`), trees.csv and world.ply (sim.forest export_dir),
map.ply (submapper.octomap export_mesh) — and measures it with build/bin/canopy-eval:
ATE of the estimate against ground truth (SE(3) alignment, 0.01 s association) — of the
odometry flown on and of the keyframes as finally estimated (keyframes.tum) — and the
map's accuracy and completeness against the world inside the region the vehicle could
see (its track's extent grown by the depth range, 0–3 m above the ground), and as the
paper measures them: against the whole world's mesh (every trunk to its top, and the
ground), sampled every 0.2 m.
"""
import argparse
import json
import math
import os
import re
import subprocess
import sys

from canopy_tools import BIN, loops

EVAL = os.path.join(BIN, "canopy-eval")

# Per-stage mean times [ms], as the paper's Table III lists them. Every stage a
# component times (ctx.time_stage("submap pose update")) is reported under its own
# name ("submap_pose_update"), so the names live in the components alone; besides them,
# the free-space grid is the planner's submap input, the estimator's inputs are listed
# per input, and planning comes from the planner's own status (the ticks that planned).
STAGE_TIMER = re.compile(r"stage '(.+)'")


def fail(message):
    sys.exit(f"tools/report: {message}")


def load_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except FileNotFoundError:
        fail(f"{path} is missing (is this a run folder written by tools/fly?)")
    except json.JSONDecodeError as e:
        fail(f"{path}: not valid JSON ({e})")


def read_tum(path):
    rows = []
    with open(path) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            rows.append([float(v) for v in line.split()[:4]])
    return rows


def canopy_eval(args):
    result = subprocess.run([EVAL] + args + ["--json"], capture_output=True, text=True)
    if result.returncode != 0:
        return {"error": result.stderr.strip()}
    return json.loads(result.stdout)


def region_of(track, margin_m):
    xs = [p[1] for p in track]
    ys = [p[2] for p in track]
    return [min(xs) - margin_m, min(ys) - margin_m, -0.2, max(xs) + margin_m, max(ys) + margin_m, 3.0]


def timing(stats, flight):
    out = {}
    for c in stats["callbacks"]:
        stage = STAGE_TIMER.fullmatch(c["callback"])
        if stage:
            out[stage.group(1).replace(" ", "_")] = round(c["mean_ms"], 3)
        elif c["type"].startswith("planner.") and c["callback"] == "input 'submaps'":
            out["free_space_grid"] = round(c["mean_ms"], 3)
    estimator = {c["callback"].replace("input ", "").strip("'"): round(c["mean_ms"], 3)
                 for c in stats["callbacks"] if c["type"].startswith("estimator.") and c["callback"].startswith("input")}
    if estimator:
        out["estimator"] = estimator
    if flight["planning"]["attempts"]:
        out["planning"] = flight["planning"]["mean_ms"]
    return out


# Instances that are not the autonomy: the simulated world and what records it.
NOT_AUTONOMY = ("sim.", "recorder.", "test.")


def autonomy_cpu(stats):
    """Core-seconds the autonomy's instances spent per simulated second: the CPU time of
    their callbacks and background jobs (stages are inside them, and carry none), not the
    simulator's or the recorders'; per instance and in total."""
    graph_s = stats["graph_time_s"]
    per_instance = {}
    for c in stats["callbacks"]:
        if c["type"].startswith(NOT_AUTONOMY) or "cpu_ms" not in c:
            continue
        per_instance[c["instance"]] = per_instance.get(c["instance"], 0.0) + c["cpu_ms"] / 1e3
    if graph_s <= 0:
        return {"core_s_per_s": None, "instances": {}}
    return {"core_s_per_s": round(sum(per_instance.values()) / graph_s, 4),
            "instances": {name: round(cpu_s / graph_s, 4) for name, cpu_s in per_instance.items()}}


def mission_outcome(flight, stats):
    # The run ends when the mission does: the stop reason holds the final word even when
    # the last MissionStatus was still in flight.
    m = dict(flight["mission"])
    reason = stats.get("reason", "")  # "<instance>: mission completed: 5 of 5 goals reached"
    if "mission completed: " in reason:
        m["state"], m["completed"] = "completed", True
    elif "mission failed: " in reason:
        m["state"], m["completed"] = "failed", False
    counted = re.search(r"([0-9]+) of ([0-9]+) goals reached", reason)
    if counted:
        m["goals_reached"], m["goals_total"] = int(counted.group(1)), int(counted.group(2))
    m["collisions"] = flight["collisions"]
    m["ended"] = reason
    return m


def seeds(stats):
    params = {i["instance"]: i["params"] for i in stats.get("instances", [])}
    found = {}
    for instance, p in params.items():
        for name in ("seed", "forest.seed"):
            if name in p:
                found[f"{instance}.{name}"] = p[name]
    return found


def metrics_of(run, with_mesh):
    flight = load_json(os.path.join(run, "flight.json"))
    stats = load_json(os.path.join(run, "stats.json"))
    m = {
        "graph": stats["graph"],
        "seed": seeds(stats),
        "mission": mission_outcome(flight, stats),
        "distance_m": flight["distance_m"],
        "duration_sim_s": flight["duration_sim_s"],
        "wall_s": round(stats["wall_s"], 3),
        "real_time_factor": round(flight["duration_sim_s"] / stats["wall_s"], 4) if stats["wall_s"] > 0 else 0,
        "speed": flight["speed"],
        "peak_rss_bytes": stats["peak_rss_bytes"],
        "timing_ms": timing(stats, flight),
        "autonomy_cpu": autonomy_cpu(stats),
    }
    truth, estimate = (os.path.join(run, n) for n in ("truth.tum", "estimate.tum"))
    ate = canopy_eval(["ate", "--ref", truth, "--est", estimate, "--format", "tum", "--align", "se3"])
    unaligned = canopy_eval(["ate", "--ref", truth, "--est", estimate, "--format", "tum", "--align", "none"])
    m["ate"] = {"rmse_m": ate.get("rmse"), "max_m": ate.get("max"), "n": ate.get("n"), "align": "se3",
                "rmse_unaligned_m": unaligned.get("rmse")}
    if "error" in ate:
        m["ate"]["error"] = ate["error"]
    # The keyframes as the estimator finally estimated them (loop corrections included),
    # which is what a SLAM system's accuracy is measured on; the odometry above is what
    # the vehicle flew on.
    keyframes = os.path.join(run, "keyframes.tum")
    if os.path.exists(keyframes) and read_tum(keyframes):
        final = canopy_eval(["ate", "--ref", truth, "--est", keyframes, "--format", "tum", "--align", "se3"])
        m["ate"]["keyframes_rmse_m"] = final.get("rmse")
        m["ate"]["keyframes_n"] = final.get("n")
    m["loops"] = loops.evaluate(os.path.join(run, "run.log"), truth)
    m["map"] = {"memory_bytes": flight["map"]["memory_bytes"], "submaps": flight["map"]["submaps"],
                "frames_integrated": flight["map"]["frames_integrated"]}
    mesh_path = os.path.join(run, "map.ply")
    if with_mesh and os.path.exists(mesh_path):
        depth_range = mapped_range(stats.get("instances", []))
        region = region_of(read_tum(truth), depth_range)
        q = canopy_eval(["mesh", "--ref", os.path.join(run, "world.ply"), "--rec", mesh_path,
                         "--region", ",".join(f"{v:.2f}" for v in region)])
        m["map"].update({"rmse_m": q.get("rmse"), "completeness_0.2": q.get("completeness_0.2"),
                         "completeness_0.5": q.get("completeness_0.5"), "region": region})
        if "error" in q:
            m["map"]["error"] = q["error"]
        world = canopy_eval(["mesh", "--ref", os.path.join(run, "world.ply"), "--rec", mesh_path,
                             "--spacing", "0.2"])
        m["map"].update({"rmse_world_m": world.get("rmse"), "completeness_world_0.2": world.get("completeness_0.2"),
                         "completeness_world_0.5": world.get("completeness_0.5")})
    return m


def mapped_range(instances):
    """How far the map reaches: the nearer of the depth stage's range (max_depth_m) and the
    submapper's own cap (max_range_m); 0 means no limit at that stage."""
    limits = [i["params"].get("max_depth_m", 0) for i in instances if i["type"].startswith("depth.")]
    limits += [i["params"].get("max_range_m", 0) for i in instances if i["type"].startswith("submapper.")]
    limits = [v for v in limits if v and v > 0]
    if not limits:
        fail("neither the depth stage nor the submapper gives the map's range")
    return min(limits)


def line_plot(plt, path, xs, ys, xlabel, ylabel, title, color):
    fig, ax = plt.subplots(figsize=(8, 3.5))
    ax.plot(xs, ys, lw=0.8, color=color)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def draw_plots(run):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    truth = read_tum(os.path.join(run, "truth.tum"))
    estimate = read_tum(os.path.join(run, "estimate.tum"))
    reference = read_tum(os.path.join(run, "reference.tum"))
    trees = []
    with open(os.path.join(run, "trees.csv")) as f:
        next(f)
        for line in f:
            x, y, r, _ = (float(v) for v in line.split(","))
            trees.append((x, y, r))

    # Overhead view (paper Fig. 4).
    fig, ax = plt.subplots(figsize=(8, 6))
    xs = [p[1] for p in truth] + [p[1] for p in estimate]
    ys = [p[2] for p in truth] + [p[2] for p in estimate]
    pad = 5
    box = (min(xs) - pad, max(xs) + pad, min(ys) - pad, max(ys) + pad)
    for x, y, r in trees:
        if box[0] - 1 < x < box[1] + 1 and box[2] - 1 < y < box[3] + 1:
            ax.add_patch(plt.Circle((x, y), r, color="saddlebrown", alpha=0.8))
    ax.plot([p[1] for p in reference], [p[2] for p in reference], "--", color="tab:orange", lw=1, label="reference")
    ax.plot([p[1] for p in estimate], [p[2] for p in estimate], color="tab:blue", lw=1.2, label="estimate")
    ax.plot([p[1] for p in truth], [p[2] for p in truth], color="black", lw=1.2, label="ground truth")
    ax.set_xlim(box[0], box[1])
    ax.set_ylim(box[2], box[3])
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.legend(loc="best")
    ax.set_title("overhead view: trunks, reference, estimate, ground truth")
    fig.tight_layout()
    fig.savefig(os.path.join(run, "overhead.png"), dpi=110)
    plt.close(fig)

    # Speed profile (paper Fig. 7), from the ground-truth track.
    t0 = truth[0][0]
    times, speeds = [], []
    for a, b in zip(truth, truth[1:]):
        dt = b[0] - a[0]
        if dt > 0:
            times.append(b[0] - t0)
            speeds.append(math.dist(a[1:4], b[1:4]) / dt)
    line_plot(plt, os.path.join(run, "speed.png"), times, speeds, "time [s]", "speed [m/s]",
              "speed (ground truth)", "tab:blue")

    # Position error of the estimate over the distance flown (no alignment: both start
    # at the same pose, so this is the drift the vehicle flew with).
    by_time = {round(p[0], 3): p for p in estimate}
    distance, last, dist_axis, errors = 0.0, None, [], []
    for p in truth:
        if last is not None:
            distance += math.dist(last[1:4], p[1:4])
        last = p
        e = by_time.get(round(p[0], 3))
        if e is not None:
            dist_axis.append(distance)
            errors.append(math.dist(e[1:4], p[1:4]))
    line_plot(plt, os.path.join(run, "error.png"), dist_axis, errors, "distance flown [m]", "position error [m]",
              "estimate − ground truth (unaligned)", "tab:red")


def flatten(prefix, value, rows):
    if isinstance(value, dict):
        for k, v in value.items():
            flatten(f"{prefix}.{k}" if prefix else k, v, rows)
    else:
        rows.append((prefix, value))


def report_html(run, metrics):
    rows = []
    flatten("", metrics, rows)
    table = "\n".join(f"<tr><td>{k}</td><td>{json.dumps(v)}</td></tr>" for k, v in rows)
    images = "".join(f'<figure><img src="{n}" alt="{n}"><figcaption>{n}</figcaption></figure>'
                     for n in ("overhead.png", "speed.png", "error.png") if os.path.exists(os.path.join(run, n)))
    outcome = "completed" if metrics["mission"]["completed"] else "NOT completed"
    with open(os.path.join(run, "report.html"), "w") as f:
        f.write(f"""<!doctype html>
<html><head><meta charset="utf-8"><title>Canopy run {os.path.basename(run)}</title>
<style>body{{font-family:sans-serif;margin:2em;max-width:1100px}} td{{padding:2px 10px;border-bottom:1px solid #ddd}}
img{{max-width:100%}} figure{{margin:1em 0}}</style></head><body>
<h1>{metrics['graph']}: mission {outcome}</h1>
<p>{metrics['mission']['goals_reached']} of {metrics['mission']['goals_total']} goals,
{metrics['mission']['collisions']} collisions, {metrics['distance_m']:.1f} m in {metrics['duration_sim_s']:.1f} s
of simulated time ({metrics['wall_s']:.0f} s wall).</p>
{images}
<h2>Metrics</h2><table>{table}</table>
<p>Files: metrics.json, stats.json, flight.json, truth.tum, estimate.tum, reference.tum, trees.csv, world.ply,
map.ply, run.log.</p>
</body></html>
""")


def evaluate(run, mesh=True, plots=True):
    """Writes run/metrics.json (the map's accuracy too when `mesh`), and the plots and
    report.html when `plots`; returns the metrics."""
    if not os.path.isdir(run):
        fail(f"{run} is not a folder")
    metrics = metrics_of(run, mesh)
    with open(os.path.join(run, "metrics.json"), "w") as f:
        json.dump(metrics, f, indent=2)
        f.write("\n")
    if plots:
        draw_plots(run)
        report_html(run, metrics)
    return metrics


def main(argv):
    parser = argparse.ArgumentParser(prog="tools/report", description=__doc__.split("\n")[0])
    parser.add_argument("run", help="the run's folder")
    parser.add_argument("--no-mesh", action="store_true", help="skip the map accuracy and completeness")
    parser.add_argument("--no-plots", action="store_true", help="skip the plots and report.html")
    args = parser.parse_args(argv)
    evaluate(args.run, mesh=not args.no_mesh, plots=not args.no_plots)
    return 0
