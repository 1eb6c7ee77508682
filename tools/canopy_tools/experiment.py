"""Runs one of the paper's experiments in simulation and writes its table beside the paper's.

    tools/experiment anchoring [--seeds N] [--first-seed N] [--distance M] [--drift F] [--yaw-drift DEG]
                               [--estimator drift|vislam] [--imu-noise K]
                               [--depth truth|sgbm] [--strategies anchor.none,anchor.rigid,anchor.elastic]
                                                     (Table I; every failure classified, tools/diagnose)
    tools/experiment mapping   [--seeds N] [--rows gt,drift,vio,slam] [--missions lawnmower,lawnmower_modified]
                               (at the paper's scale: --missions lawnmower_paper,lawnmower_modified_paper)
                                                     (Table II)
    tools/experiment timing    [--seeds N]                   (Table III)
    tools/experiment density   [--seeds N] [--densities 378,467,700]
                               (the default mission in denser forests: the paper's 467 trees/ha and beyond)
    common: [--out DIR] [--jobs J | --cluster tcp://SCHEDULER:PORT] [--first-seed N] [--set INSTANCE.PARAM=VALUE]...

Each run flies (canopy_tools.fly) a variant of a launch/forest_*.yaml graph: a graph
file in the run's folder that `extends` the launch graph, leaving out the instances it
swaps and defining them anew (the launch graph's own definition with its type changed,
or a ground-truth stage), with the run's seeds (forest, sensor noise, drift, planner)
set by --set. Results: DIR (default results/experiment-NAME-<time>/) with one folder per
run, table.md and table.json. Defaults finish in tens of minutes on 2 cores; the paper's
scale is `anchoring --seeds 20 --distance 80` and `mapping --seeds 5` (hours). With
--cluster the runs are tasks on a Dask distributed cluster (README.md, "Experiments on more
machines", says how to start one); the tables come out the same.
"""
import argparse
import datetime
import json
import math
import os
import subprocess
import sys

import yaml

from canopy_tools import BIN, ROOT, diagnosis
from canopy_tools import loops as loops_module
from canopy_tools.fly import fly as fly_graph
from canopy_tools.runs import Run, run_all

EXTRA_SETS = []  # --set: applied to every run
LAUNCH = os.path.join(ROOT, "launch")

PAPER_TABLE_I = {"anchor.none": 40, "anchor.rigid": 75, "anchor.elastic": 95}
PAPER_TABLE_II = {  # mission → configuration → (RMSE m, completeness 20 cm %, 50 cm %, ATE m)
    "lawnmower": {"gt": (0.058, 34.60, 51.97, None), "vio": (0.284, 24.23, 44.28, 1.33),
                  "slam": (0.178, 25.55, 46.59, 0.74)},
    "lawnmower_modified": {"gt": (0.058, 36.71, 54.65, None), "vio": (0.334, 24.90, 46.38, 1.26),
                           "slam": (0.118, 30.91, 50.13, 0.51)},
}
# The paper's figures are for its missions of about 1.9 and 2.4 km; the default ones are small versions.
PAPER_TABLE_II["lawnmower_paper"] = PAPER_TABLE_II["lawnmower"]
PAPER_TABLE_II["lawnmower_modified_paper"] = PAPER_TABLE_II["lawnmower_modified"]
# Table II's missions, the graphs that fly them and their size.
MAPPING_MISSIONS = {"lawnmower": "forest_lawnmower", "lawnmower_modified": "forest_mission",
                    "lawnmower_paper": "forest_paper_lawnmower",
                    "lawnmower_modified_paper": "forest_paper_lawnmower_modified"}
MISSION_SIZES = {"lawnmower": "30 m × 20 m, 3 lanes", "lawnmower_modified": "30 m × 20 m, 3 lanes",
                 "lawnmower_paper": "116 m × 112 m, 15 lanes (1.85 km)",
                 "lawnmower_modified_paper": "116 m × 110 m, 11 lanes (2.43 km)"}
# Table II's rows: the instances swapped into the mission graphs, and --set lines.
MAPPING_ROWS = {"gt": (dict(estimator="estimator.truth", truth_depth=True), []),
                "drift": (dict(estimator="estimator.drift", truth_depth=False), []),
                "vio": (dict(estimator="estimator.vislam", truth_depth=False), []),
                "slam": (dict(estimator="estimator.vislam", truth_depth=False), ["estimator.mode=slam"])}
PAPER_TABLE_III = [  # stage, our metrics.json key, paper's mean ms (Jetson Orin NX, learned depth, OKVIS2)
    ("Depth inference", "depth", 217),
    ("Depth integration", "integration", 56),
    ("Trajectory anchoring", "anchoring", 0.19),
    ("Submap pose updates", "submap_pose_update", 0.002),
    ("Keypoint detection", "keypoint_detection", 13),
    ("Landmark matching", "matching", 39),
    ("Graph optimization", "optimisation", 52),
    ("Planning (not in the paper's table)", "planning", None),
    ("Free-space grid per submap (ours)", "free_space_grid", None),
    ("Trajectory update on estimator updates (ours)", "trajectory_update", None),
    ("MPC (ours)", "control", None),
]

# The simulator's rendered depth instead of stereo, at depth.sgbm's 5 Hz.
DEPTH_TRUTH = {"type": "depth.truth", "process": "autonomy", "params": {"max_depth_m": 6.5, "frame_stride": 3},
               "inputs": {"truth": "/sim/depth"}, "outputs": {"depth": "/depth"}}

# estimator.vislam in the loop as launch/forest_vio_mission.yaml flies it: VIO from the
# simulator's stereo pair and IMU (which the mission graph's simulator must then publish).
VIO_MISSION = "forest_vio_mission"
DEFAULT_MISSION = "forest_mission"  # tools/demo's
VIO_GRAPH = os.path.join(LAUNCH, VIO_MISSION + ".yaml")
# The autonomy stack the mission graphs include, with the drift stand-in as its estimator.
AUTONOMY_GRAPH = os.path.join(LAUNCH, "forest_autonomy.yaml")


def included_files(path, graph):
    """The files a graph file includes or extends, as paths."""
    refs = []
    for key in ("extends", "include"):
        value = graph.get(key)
        for item in value if isinstance(value, list) else [value] if value else []:
            refs.append(item["file"] if isinstance(item, dict) else item)
    return [os.path.join(os.path.dirname(path), ref) for ref in refs]


def instance(path, name):
    """The definition of instance `name` in the graph file `path` or a file it includes."""
    with open(path) as f:
        graph = yaml.safe_load(f)
    if name in (graph.get("components") or {}):
        return graph["components"][name]
    for included in included_files(path, graph):
        found = instance(included, name)
        if found is not None:
            return found
    return None


def variant(run_dir, graph, anchor=None, estimator=None, truth_depth=False):
    """run_dir/<graph>.yaml: launch/<graph>.yaml with the named stages swapped."""
    base = os.path.join(LAUNCH, graph + ".yaml")

    def own(name, graph_file=base):
        body = instance(graph_file, name)
        if body is None:
            sys.exit(f"tools/experiment: no instance '{name}' in {graph_file} or its includes")
        return body

    swapped = {}
    if anchor:
        swapped["anchor"] = dict(own("anchor"), type=anchor)
    if estimator == "estimator.vislam":
        sim = own("sim")
        swapped["sim"] = dict(sim, outputs=dict(sim["outputs"], imu="/imu"))
        swapped["estimator"] = own("estimator", VIO_GRAPH)
    elif estimator:  # the drift stand-in's definition, whatever the graph flies on
        body = dict(own("estimator", AUTONOMY_GRAPH), type=estimator)
        if estimator == "estimator.truth":
            body.pop("params", None)  # the drift stand-in's parameters
        swapped["estimator"] = body
    if truth_depth:
        swapped["depth"] = DEPTH_TRUTH
    swaps = ", ".join(f"{name} {body['type']}" for name, body in swapped.items())
    text = (f"# tools/experiment: {graph}.yaml with {swaps}\n"
            + yaml.safe_dump({"extends": {"file": base, "except": list(swapped)}}, default_flow_style=None,
                             sort_keys=False)
            + yaml.safe_dump({"components": swapped}, default_flow_style=None, sort_keys=False))
    path = os.path.join(run_dir, graph + ".yaml")
    with open(path, "w") as f:
        f.write(text)
    return path


def estimator_seeded(estimator):
    return estimator == "estimator.drift"


def fly_run(run, run_dir):
    """Flies one run into run_dir (its graph, fly.log and results there), here or on a
    cluster's worker."""
    graph_path = (variant(run_dir, run.graph, **dict(run.swaps)) if run.swaps
                  else os.path.join(LAUNCH, run.graph + ".yaml"))
    seeds = [f"sim.forest.seed={run.seed}", f"sim.seed={run.seed}", f"planner.seed={run.seed}"]
    if run.seed_estimator:
        seeds.append(f"estimator.seed={run.seed}")
    with open(os.path.join(run_dir, "fly.log"), "w") as log:
        try:
            fly_graph(graph_path, run_dir, mesh=run.mesh, plots=False, sets=seeds + list(run.sets), echo=log)
        except (SystemExit, OSError, ValueError, KeyError) as e:  # a failed evaluation fails this run only
            log.write(f"tools/experiment: the run's evaluation failed: {e}\n")


def run_experiment(runs, args, out):
    """[(run, metrics or None)] of every run, flown as --jobs / --cluster say."""
    return run_all(runs, out, fly_run, jobs=args.jobs, cluster=args.cluster)


def clear_origin_y(seed, args, out):
    """The out-and-back's lateral offset (≤ 5 m) that keeps every goal 1 m clear of the
    trunks of this seed's forest, so a mission fails by flying, not by an unreachable goal."""
    world = os.path.join(out, f"world-seed{seed}")
    subprocess.run([os.path.join(BIN, "canopy-world"), "--out", world, "--seed", str(seed),
                    "--size", str(args.forest_size), "--trees-per-hectare", "378"],
                   check=True, capture_output=True)
    with open(os.path.join(world, "trees.csv")) as f:
        trees = [tuple(float(v) for v in line.split(",")[:3]) for line in list(f)[1:]]
    xs = [k * 20.0 for k in range(int(args.distance // 20) + 1)] + [args.distance]
    for step in range(0, 41):
        y = (step + 1) // 2 * 0.25 * (1 if step % 2 else -1)
        if all(math.hypot(tx - x, ty - y) >= r + 1.0 for x in xs for tx, ty, r in trees):
            return y
    sys.exit(f"tools/experiment: no clear out-and-back line within 5 m for seed {seed}")


def simulator_rig(graph_path):
    """The rig file (camera, IMU noise) that the graph's simulator renders, parsed."""
    sim = instance(graph_path, "sim") or {}
    rig = sim.get("params", {}).get("rig")
    if not rig:
        sys.exit(f"tools/experiment: {graph_path} has no instance 'sim' with a 'rig' parameter")
    try:
        with open(os.path.join(ROOT, rig)) as f:
            return yaml.safe_load(f)
    except OSError as e:
        sys.exit(f"tools/experiment: cannot read the rig file '{rig}' of {graph_path}'s simulator: {e}")


def unmodelled_imu_noise(factor):
    """--set lines for the simulator's extra IMU white noise: `factor` times the rig's
    noise densities, which the estimator (reading the rig's) does not know of."""
    imu = simulator_rig(os.path.join(LAUNCH, "forest_out_and_back.yaml"))["imu"]
    return [f"sim.imu.extra_gyro_noise_density={factor * imu['gyro_noise_density']:.6g}",
            f"sim.imu.extra_accel_noise_density={factor * imu['accel_noise_density']:.6g}"]


def anchoring_estimator(args):
    """The estimator instance's type and its --set lines: the drift stand-in, or
    estimator.vislam in mode slam with unmodelled IMU noise (the paper's setup)."""
    if args.estimator == "vislam":
        return "estimator.vislam", ["estimator.mode=slam"] + unmodelled_imu_noise(args.imu_noise)
    return None, [f"estimator.drift_fraction={args.drift}", f"estimator.yaw_drift_deg_per_m={args.yaw_drift}"]


def anchoring(args, out):
    runs = []
    estimator, estimator_sets = anchoring_estimator(args)
    seeds = list(range(args.first_seed, args.first_seed + args.seeds))
    origins = {seed: clear_origin_y(seed, args, out) for seed in seeds}
    strategies = [s for s in PAPER_TABLE_I if s in args.strategies]
    for strategy in strategies:
        for seed in seeds:
            sets = [f"mission.distance_m={args.distance}", f"mission.origin.y={origins[seed]}",
                    f"sim.forest.size_m={args.forest_size}"] + estimator_sets + EXTRA_SETS
            swaps = (("anchor", strategy), ("estimator", estimator), ("truth_depth", args.depth == "truth"))
            runs.append(Run(f"{strategy}-seed{seed}", "forest_out_and_back", swaps, seed, tuple(sets), mesh=False,
                            seed_estimator=estimator is None))
    results = run_experiment(runs, args, out)
    rows, table = [], {}
    for strategy in strategies:
        paper = PAPER_TABLE_I[strategy]
        runs = []
        for run, m in results:
            if dict(run.swaps)["anchor"] != strategy:
                continue
            run_dir = os.path.join(out, run.name)
            if m is None:
                runs.append({"seed": run.seed, "completed": False, "collisions": 0, "cause": "run_failed",
                             "detail": f"no metrics.json: see {run_dir}/fly.log"})
                continue
            d = diagnosis.diagnose(run_dir)
            d["seed"] = run.seed
            runs.append(d)
        done = [r for r in runs if r["completed"]]
        collisions = sum(r["collisions"] for r in runs)
        errors = [lc for r in runs for lc in r.get("loop_closures", [])]
        causes = {}
        for r in runs:
            if not r["completed"]:
                causes[r["cause"]] = causes.get(r["cause"], 0) + 1
        pct = 100.0 * len(done) / len(runs)
        mean_err = sum(e["mean_m"] for e in errors) / len(errors) if errors else None
        max_err = max((e["max_m"] for e in errors), default=None)
        deformations = sum(r.get("deformations") or 0 for r in runs)
        speed_max = max((r.get("speed_max", 0) for r in runs), default=0)
        table[strategy] = {"completed_pct": pct, "runs": len(runs), "completed": len(done),
                           "with_collision": sum(1 for r in runs if r["collisions"] > 0), "collisions": collisions,
                           "failure_causes": causes, "deformations": deformations,
                           "error_after_loop_closure_mean_m": mean_err, "error_after_loop_closure_max_m": max_err,
                           "loop_closures": len(errors), "speed_max": speed_max,
                           "paper_completed_pct": paper, "per_run": runs}
        fmt = lambda v: "–" if v is None else f"{v:.2f}"
        cause_text = ", ".join(f"{k} {v}" for k, v in sorted(causes.items())) or "–"
        rows.append(f"| {strategy} | {pct:.0f} ({len(done)}/{len(runs)}) | {collisions} | {cause_text} | "
                    f"{fmt(mean_err)} / {fmt(max_err)} | {deformations} | {speed_max:.2f} | {paper} |")
    md = ["| strategy | completed missions % (ours) | collisions | failure causes | error to the reference "
          "after loop closures, mean / max m | deformations | peak speed m/s | paper Table I % |",
          "|---|---|---|---|---|---|---|---|"] + rows
    estimated_by = (f"estimator.vislam (SLAM) with unmodelled IMU white noise of {args.imu_noise:g} × the rig's "
                    f"noise densities" if estimator else
                    f"estimator.drift {args.drift * 100:.1f} % of distance + {args.yaw_drift} deg/m yaw")
    settings = (f"out-and-back {args.distance} m × 3 legs in a {args.forest_size} m forest of 378 trees/ha, "
                f"{estimated_by}, loop closures on return, depth.{args.depth}, seeds {seeds[0]}–{seeds[-1]}, "
                f"each seed's line offset sideways to keep goals clear of trunks; errors over the {diagnosis.WINDOW_AFTER_LOOP_S:.0f} s after each "
                f"loop closure" + (f"; every run with {' '.join(EXTRA_SETS)}" if EXTRA_SETS else ""))
    return table, md, settings


def mapping(args, out):
    configs = {name: config for name, config in MAPPING_ROWS.items() if name in args.rows}
    runs, keys = [], {}
    for mission, graph in MAPPING_MISSIONS.items():
        if mission not in args.missions:
            continue
        for name, (config, sets) in configs.items():
            for seed in range(args.first_seed, args.first_seed + args.seeds):
                run = Run(f"{mission}-{name}-seed{seed}", graph, tuple(config.items()), seed, tuple(sets + EXTRA_SETS),
                          seed_estimator=estimator_seeded(config["estimator"]))
                runs.append(run)
                keys[run.name] = (mission, name, seed)
    results = [(keys[run.name], m) for run, m in run_experiment(runs, args, out)]
    md = ["| mission | poses + depth | map RMSE m (track band / whole world) | compl. 20 / 50 cm % (paper's: whole world) | "
          "compl. 20 / 50 cm % (track band) | ATE odometry m | ATE keyframes m | loops | map memory MB | collisions | "
          "paper (RMSE, 20 cm, 50 cm, ATE) |",
          "|---|---|---|---|---|---|---|---|---|---|---|"]
    table = {}
    for (mission, name, seed), m in results:
        paper = PAPER_TABLE_II[mission][name if name in ("gt", "slam") else "vio"]
        key = f"{mission}/{name}/seed{seed}"
        if not m or "rmse_m" not in m["map"]:
            table[key] = {"error": "run or evaluation failed"}
            md.append(f"| {mission} (seed {seed}) | {name} | – | – | – | – | – | – | – | – | {paper} |")
            continue
        entry = {"map_rmse_m": m["map"]["rmse_m"], "completeness_0.2": m["map"]["completeness_0.2"],
                 "completeness_0.5": m["map"]["completeness_0.5"],
                 "completeness_world_0.2": m["map"].get("completeness_world_0.2"),
                 "completeness_world_0.5": m["map"].get("completeness_world_0.5"),
                 "map_rmse_world_m": m["map"].get("rmse_world_m"), "ate_m": m["ate"]["rmse_m"],
                 "ate_unaligned_m": m["ate"]["rmse_unaligned_m"], "ate_keyframes_m": m["ate"].get("keyframes_rmse_m"),
                 "loops": m["loops"], "memory_bytes": m["map"]["memory_bytes"], "distance_m": m["distance_m"],
                 "completed": m["mission"]["completed"], "collisions": m["mission"]["collisions"],
                 "paper": paper}
        table[key] = entry
        label = {"gt": "ground-truth poses + ground-truth depth", "drift": "estimator.drift + depth.sgbm",
                 "vio": "estimator.vislam (VIO) + depth.sgbm", "slam": "estimator.vislam (SLAM) + depth.sgbm"}[name]
        paper_label = {"gt": "GT", "slam": "SLAM"}.get(name, "VIO")
        loops = f"{entry['loops']['closed']} ({entry['loops']['false']} false)" if name == "slam" else "–"
        pct = lambda v: "–" if v is None else f"{100 * v:.1f}"
        world_rmse = "–" if entry["map_rmse_world_m"] is None else f"{entry['map_rmse_world_m']:.3f}"
        md.append(f"| {mission} (seed {seed}) | {label} | {entry['map_rmse_m']:.3f} / {world_rmse} | "
                  f"{pct(entry['completeness_world_0.2'])} / {pct(entry['completeness_world_0.5'])} | "
                  f"{pct(entry['completeness_0.2'])} / {pct(entry['completeness_0.5'])} | "
                  f"{entry['ate_m']:.3f} | {entry['ate_keyframes_m'] or float('nan'):.3f} | {loops} | "
                  f"{entry['memory_bytes'] / 1e6:.0f} | {entry['collisions']} | "
                  f"{paper_label}: {paper[0]}, {paper[1]}, {paper[2]}, {paper[3] or '–'} |")
    md += ate_ratios(table)
    sizes = "; ".join(f"{mission} {MISSION_SIZES[mission]}" for mission in MAPPING_MISSIONS if mission in args.missions)
    settings = (f"0.1 m voxels, 378 trees/ha, {sizes}; completeness as the paper's (the share of the world mesh's "
                "vertices with a reconstructed point within 20 / 50 cm, over the whole world) and within the track "
                "band (the world inside the track's extent grown by the depth range, 0–3 m above the ground); "
                "ATE after SE(3) alignment; a loop is "
                f"false when its measured motion errs by more than {loops_module.FALSE_POSITION_M} m or "
                f"{loops_module.FALSE_YAW_DEG}° from the truth's")
    return table, md, settings


def ate_ratios(table):
    """Per mission, mean ATE of SLAM over mean ATE of VIO (odometry and final keyframes) on
    the seeds that both evaluated."""
    lines = []
    for mission, rows in PAPER_TABLE_II.items():
        means = []
        for key in ("ate_m", "ate_keyframes_m"):
            pairs = [(entry[key], table[f"{mission}/vio/{seed}"][key]) for k, entry in table.items()
                     for m, name, seed in [k.split("/")]
                     if m == mission and name == "slam" and entry.get(key) is not None
                     and table.get(f"{mission}/vio/{seed}", {}).get(key) is not None]
            means.append((sum(p[0] for p in pairs) / len(pairs), sum(p[1] for p in pairs) / len(pairs), len(pairs))
                         if pairs else None)
        if all(means):
            (so, vo, n), (sk, vk, _) = means
            paper = rows["slam"][3] / rows["vio"][3]
            lines.append(f"| {mission}: mean ATE SLAM / VIO over {n} seeds | | | | | {so:.3f} / {vo:.3f} = "
                         f"{so / vo:.2f} | {sk:.3f} / {vk:.3f} = {sk / vk:.2f} | | | | paper: {rows['slam'][3]} / "
                         f"{rows['vio'][3]} = {paper:.2f} |")
    return lines


def slam_mission_lines(table, args):
    """tools/bench slam_mission: each seed of the modified lawnmower on SLAM, beside VIO."""
    lines = []
    for seed in range(args.first_seed, args.first_seed + args.seeds):
        slam = table.get(f"lawnmower_modified/slam/seed{seed}", {})
        vio = table.get(f"lawnmower_modified/vio/seed{seed}", {})
        if "ate_m" not in slam:
            continue
        lines.append({"bench": "slam_mission", "mission": "lawnmower_modified", "estimator": "vislam", "mode": "slam",
                      "seed": seed, "loops": slam["loops"]["closed"], "false_loops": slam["loops"]["false"],
                      "ate_m": slam["ate_m"], "ate_keyframes_m": slam["ate_keyframes_m"],
                      "ate_vio_m": vio.get("ate_m"), "ate_vio_keyframes_m": vio.get("ate_keyframes_m"),
                      "map_rmse_m": slam["map_rmse_m"], "completeness_0.2": slam["completeness_0.2"],
                      "memory_bytes": slam["memory_bytes"], "distance_m": slam["distance_m"],
                      "collisions": slam["collisions"]})
    return lines


def density_run_name(trees, seed):
    return f"trees{trees:g}-seed{seed}"


def density(args, out):
    """The default mission (launch/forest_mission.yaml as it is: SLAM, depth.sgbm) in forests
    of each --densities, every seed: completion, collisions and speed (denser forests leave
    the planner narrower gaps)."""
    runs, keys = [], {}
    for trees in args.densities:
        for seed in range(args.first_seed, args.first_seed + args.seeds):
            run = Run(density_run_name(trees, seed), DEFAULT_MISSION, (), seed,
                      tuple([f"sim.forest.trees_per_hectare={trees:g}"] + EXTRA_SETS), mesh=False,
                      seed_estimator=False)
            runs.append(run)
            keys[run.name] = (trees, seed)
    results = [(keys[run.name], m) for run, m in run_experiment(runs, args, out)]
    md = ["| trees/ha | seed | completed | goals | collisions | mean / max speed m/s | distance m | duration s | "
          "ATE m | loops (false) |", "|---|---|---|---|---|---|---|---|---|---|"]
    table = {}
    for (trees, seed), m in results:
        key = f"{trees:g}/seed{seed}"
        if not m:
            table[key] = {"error": "run or evaluation failed"}
            md.append(f"| {trees:g} | {seed} | run failed (see {density_run_name(trees, seed)}/fly.log) | | | | | | | |")
            continue
        mission = m["mission"]
        entry = {"trees_per_hectare": trees, "seed": seed, "completed": mission["completed"],
                 "goals_reached": mission.get("goals_reached"), "goals_total": mission.get("goals_total"),
                 "collisions": mission["collisions"], "ended": mission.get("ended"),
                 "speed_mean": m["speed"]["mean"], "speed_max": m["speed"]["max"],
                 "distance_m": m["distance_m"], "duration_s": m["duration_sim_s"], "ate_m": m["ate"]["rmse_m"],
                 "loops": m["loops"]["closed"], "false_loops": m["loops"]["false"]}
        table[key] = entry
        md.append(f"| {trees:g} | {seed} | {'yes' if entry['completed'] else 'no: ' + str(entry['ended'])} | "
                  f"{entry['goals_reached']} / {entry['goals_total']} | {entry['collisions']} | "
                  f"{entry['speed_mean']:.2f} / {entry['speed_max']:.2f} | {entry['distance_m']:.0f} | "
                  f"{entry['duration_s']:.0f} | {entry['ate_m']:.3f} | {entry['loops']} ({entry['false_loops']}) |")
    for trees in args.densities:
        rows = [e for k, e in table.items() if k.startswith(f"{trees:g}/") and "error" not in e]
        if rows:
            md.append(f"| **{trees:g}: all seeds** | {len(rows)} of {args.seeds} evaluated | "
                      f"{sum(e['completed'] for e in rows)} | "
                      f"{sum(e['goals_reached'] or 0 for e in rows)} / {sum(e['goals_total'] or 0 for e in rows)} | "
                      f"{sum(e['collisions'] for e in rows)} | "
                      f"{sum(e['speed_mean'] for e in rows) / len(rows):.2f} (mean) | | | "
                      f"{sum(e['ate_m'] for e in rows) / len(rows):.3f} (mean) | "
                      f"{sum(e['loops'] for e in rows)} ({sum(e['false_loops'] for e in rows)}) |")
    settings = (f"launch/{DEFAULT_MISSION}.yaml as it is (the modified lawnmower, 30 m × 20 m, 3 lanes, on "
                "estimator.vislam in mode slam and depth.sgbm) in forests of "
                f"{', '.join(f'{t:g}' for t in args.densities)} trees/ha (the paper's real forest: 467), seeds "
                f"{args.first_seed}–{args.first_seed + args.seeds - 1}; speed over the flight"
                + (f"; every run with {' '.join(EXTRA_SETS)}" if EXTRA_SETS else ""))
    return table, md, settings


def timing(args, out):
    runs = [Run(f"forest_vio_mission-seed{seed}", VIO_MISSION, (), seed, tuple(EXTRA_SETS), mesh=False,
                seed_estimator=False) for seed in range(args.first_seed, args.first_seed + args.seeds)]
    results = [m for _, m in run_experiment(runs, args, out) if m]
    if not results:
        sys.exit(f"tools/experiment: no run of {VIO_GRAPH} was evaluated; see the fly.log files in {out}")
    # The stages are named by the components that time them (timing_ms.<stage>): a row
    # whose stage no run timed is a renamed or lost stage, said so rather than left blank.
    timed = sorted({key for m in results for key in m["timing_ms"]})
    missing = [key for _, key, _ in PAPER_TABLE_III if key not in timed]
    if missing:
        print(f"tools/experiment: no run timed the stage(s) {', '.join(missing)}; the runs timed: "
              f"{', '.join(timed)}", file=sys.stderr)
    md = ["| stage | ours, mean ms | paper Table III, mean ms |", "|---|---|---|"]
    table = {}
    for stage, key, paper in PAPER_TABLE_III:
        values = [m["timing_ms"][key] for m in results if key in m["timing_ms"]]
        ours = sum(values) / len(values) if values else None
        table[stage] = {"stage": key, "ours_ms": ours, "paper_ms": paper}
        md.append(f"| {stage} (`{key}`) | {f'{ours:.3f}' if ours is not None else 'not timed'} | "
                  f"{paper if paper is not None else '–'} |")
    settings = ("launch/forest_vio_mission.yaml (the default mission on estimator.vislam in mode vio), on this "
                "machine's CPU (depth.sgbm + WLS at 320×240 instead of a learned network on a GPU), lockstep, means "
                "over every call")
    return table, md, settings


def tree_densities(text):
    """--densities: positive numbers of trees per hectare, comma-separated."""
    densities = []
    for item in text.split(","):
        try:
            value = float(item)
        except ValueError:
            value = float("nan")  # refused below, with the numbers that are not > 0
        if not value > 0:
            raise argparse.ArgumentTypeError(f"'{item}' is not a number of trees per hectare (> 0), in '{text}'")
        densities.append(value)
    return densities


def main(argv):
    parser = argparse.ArgumentParser(prog="tools/experiment", description=__doc__.split("\n")[0])
    parser.add_argument("name", choices=["anchoring", "mapping", "timing", "density"])
    parser.add_argument("--seeds", type=int, default=None, help="runs per configuration")
    parser.add_argument("--first-seed", type=int, default=1, help="the seeds are N … N+seeds−1 (held-out seeds: any other N)")
    parser.add_argument("--distance", type=float, default=40, help="anchoring: out-and-back distance [m]")
    parser.add_argument("--drift", type=float, default=0.01, help="anchoring: position drift per metre")
    parser.add_argument("--yaw-drift", type=float, default=0.005,
                        help="anchoring: heading drift [deg/m], which bends the estimated track too")
    parser.add_argument("--estimator", choices=["drift", "vislam"], default="drift",
                        help="anchoring: the drift stand-in (--drift, --yaw-drift) or estimator.vislam in mode slam")
    parser.add_argument("--imu-noise", type=float, default=2.0,
                        help="anchoring with --estimator vislam: the simulator's extra IMU white noise, unknown to "
                             "the estimator, as a multiple of the rig's noise densities (0: none)")
    parser.add_argument("--forest-size", type=float, default=200,
                        help="anchoring: side of the forest [m] (the legs must stay inside it)")
    parser.add_argument("--strategies", type=lambda text: text.split(","), default=list(PAPER_TABLE_I),
                        help="anchoring: comma-separated subset of " + ",".join(PAPER_TABLE_I))
    parser.add_argument("--rows", type=lambda text: text.split(","), default=list(MAPPING_ROWS),
                        help="mapping: comma-separated subset of " + ",".join(MAPPING_ROWS))
    parser.add_argument("--missions", type=lambda text: text.split(","), default=["lawnmower", "lawnmower_modified"],
                        help="mapping: comma-separated subset of " + ",".join(MAPPING_MISSIONS)
                        + " (default: the two default-size ones; the paper-scale ones take hours)")
    parser.add_argument("--densities", type=tree_densities, default=[378, 467, 700],
                        help="density: trees per hectare, comma-separated")
    parser.add_argument("--depth", choices=["truth", "sgbm"], default="truth",
                        help="anchoring: depth.truth isolates trajectory adaptation from depth errors")
    parser.add_argument("--jobs", type=int, default=1, help="runs at a time")
    parser.add_argument("--cluster", metavar="tcp://SCHEDULER:PORT",
                        help="run every flight as a task on this Dask distributed cluster (its workers: Canopy "
                             "checkouts at this commit, built; see canopy_tools.runs) instead of here")
    parser.add_argument("--set", action="append", default=[], metavar="INSTANCE.PARAM=VALUE",
                        help="a parameter for every run (a variant to measure), repeatable")
    parser.add_argument("--bench", action="store_true",
                        help="also print the JSON lines tools/bench collects: anchoring one per strategy "
                             "(anchoring_missions), mapping one per seed of the modified lawnmower on SLAM "
                             "(slam_mission)")
    parser.add_argument("--out", help="results folder")
    args = parser.parse_args(argv)
    EXTRA_SETS.extend(args.set)
    for option, given, valid in (("--rows", args.rows, MAPPING_ROWS), ("--missions", args.missions, MAPPING_MISSIONS)):
        unknown = [v for v in given if v not in valid]
        if unknown:
            parser.error(f"unknown {option} {', '.join(unknown)}; valid: {', '.join(valid)}")
    unknown = [s for s in args.strategies if s not in PAPER_TABLE_I]
    if unknown:
        sys.exit(f"tools/experiment: unknown strategy {', '.join(unknown)}; valid: {', '.join(PAPER_TABLE_I)}")
    if args.seeds is None:
        args.seeds = {"anchoring": 3, "mapping": 1, "timing": 1, "density": 2}[args.name]
    stamp = datetime.datetime.now().strftime("%Y%m%d-%H%M%S")
    out = os.path.abspath(args.out or os.path.join(ROOT, "results", f"experiment-{args.name}-{stamp}"))
    os.makedirs(out, exist_ok=True)
    experiments = {"anchoring": anchoring, "mapping": mapping, "timing": timing, "density": density}
    table, md, settings = experiments[args.name](args, out)
    with open(os.path.join(out, "table.json"), "w") as f:
        json.dump({"experiment": args.name, "settings": settings, "rows": table}, f, indent=2)
        f.write("\n")
    text = f"# Experiment: {args.name}\n\n{settings}\n\n" + "\n".join(md) + "\n"
    with open(os.path.join(out, "table.md"), "w") as f:
        f.write(text)
    print(text + f"\ntools/experiment: {out}")
    if args.bench and args.name == "mapping":
        for line in slam_mission_lines(table, args):
            print(json.dumps(line))
    if args.bench and args.name == "anchoring":  # the lines tools/bench collects
        for strategy, row in table.items():
            print(json.dumps({"bench": "anchoring_missions", "strategy": strategy, "depth": args.depth,
                              "seeds": args.seeds, "first_seed": args.first_seed, "distance_m": args.distance,
                              "runs": row["runs"], "completed": row["completed"], "collisions": row["collisions"],
                              "speed_max": row["speed_max"], "failure_causes": row["failure_causes"],
                              "error_after_loop_closure_max_m": row["error_after_loop_closure_max_m"]}))
    return 0
