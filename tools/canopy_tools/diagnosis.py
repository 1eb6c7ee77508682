"""Why one flight failed, and how far the drone was from its reference after each loop closure.

    tools/diagnose RUN_DIR [RUN_DIR...]    prints one JSON object per run

Reads a `tools/fly` folder: run.log (the simulator's contacts, the estimator's loop
closures, the planner's warnings, the anchor's deformation count), metrics.json,
truth.tum, estimate.tum, reference.tum (what the controller was given) and trees.csv.
The reference is in the estimate's frame; it is carried into the true frame by the
vehicle's own offset, true + (reference − estimate), which is exact for position drift
and off by yaw drift × the offset (centimetres here).

Causes of a failed run (the first that applies). A collision is "after a correction"
(suffix _after_correction) when a loop closure came less than 10 s before it:
  through_trunk        the reference itself, in the true frame, came closer to the trunk than
                       the simulator's collision radius: the planner accepted, or the
                       correction left, a path that the real forest blocks
  margin_lost          the reference kept the collision radius but not the planner's robot
                       radius (the map was off the true trunk by up to their difference), and
                       the drone's tracking error took the rest
  tracking             the reference kept the robot radius from the trunk; the drone left it
  start_blocked        timed out after the planner refused its own start again and again
                       ("start not in known free space")
  goal_unreachable     timed out while the planner found no way closer (turning to look,
                       no solution)
  timeout_other        timed out for none of the reasons above
"""
import bisect
import json
import math
import os
import re
import sys

from canopy_tools import ROOT
from canopy_tools.report import read_tum  # rows of t, x, y, z

AFTER_CORRECTION_S = 10.0
WINDOW_AFTER_LOOP_S = 5.0

LOG_TIME = re.compile(r"^\[(\d+\.\d+)s (\w+)\] (\w[\w.]*): (.*)$")


class Track:
    """Positions by time, linearly interpolated."""

    def __init__(self, rows):
        self.t = [r[0] for r in rows]
        self.p = [r[1:4] for r in rows]

    def at(self, t):
        if not self.t:
            return None
        i = bisect.bisect_left(self.t, t)
        if i <= 0:
            return self.p[0]
        if i >= len(self.t):
            return self.p[-1]
        t0, t1 = self.t[i - 1], self.t[i]
        f = 0.0 if t1 == t0 else (t - t0) / (t1 - t0)
        return tuple(a + f * (b - a) for a, b in zip(self.p[i - 1], self.p[i]))


def log_events(path):
    events = []
    with open(path, errors="replace") as f:
        for line in f:
            m = LOG_TIME.match(line.strip())
            if m:
                events.append((float(m.group(1)), m.group(2), m.group(3), m.group(4)))
    return events


def parameter(run_dir, type_name, name, default):
    """A parameter of the run's first instance of `type_name` (stats.json), else `default`."""
    try:
        stats = json.load(open(os.path.join(run_dir, "stats.json")))
    except (OSError, json.JSONDecodeError):
        return default
    for instance in stats.get("instances", []):
        if instance.get("type") == type_name:
            return instance.get("params", {}).get(name, default)
    return default


def body_radius(run_dir):
    """The simulated body's collision radius: body.radius_m of the run's rig file."""
    rig = parameter(run_dir, "sim.forest", "rig", "")
    path = rig if os.path.isabs(rig) else os.path.join(ROOT, rig)
    try:
        text = open(path).read()
    except OSError as e:
        sys.exit(f"tools/diagnose: cannot read the run's rig file '{rig}': {e}")
    body = re.search(r"^body:\s*\n(?:\s+.*\n)*?\s+radius_m:\s*([0-9.eE+-]+)", text, re.MULTILINE)
    if not body:
        sys.exit(f"tools/diagnose: the rig file '{path}' has no body.radius_m")
    return float(body.group(1))


def distance(a, b):
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))


def diagnose(run_dir):
    metrics = json.load(open(os.path.join(run_dir, "metrics.json")))
    mission = metrics["mission"]
    events = log_events(os.path.join(run_dir, "run.log"))
    truth = Track(read_tum(os.path.join(run_dir, "truth.tum")))
    estimate = Track(read_tum(os.path.join(run_dir, "estimate.tum")))
    reference = Track(read_tum(os.path.join(run_dir, "reference.tum")))
    with open(os.path.join(run_dir, "trees.csv")) as f:
        trees = [tuple(float(v) for v in line.split(",")[:3]) for line in list(f)[1:]]

    def off_reference(t):
        e, r = estimate.at(t), reference.at(t)
        return distance(e, r) if e and r and reference.t and t >= reference.t[0] else 0.0

    def reference_in_truth(t):
        tr, e, r = truth.at(t), estimate.at(t), reference.at(t)
        return tuple(a + (c - b) for a, b, c in zip(tr, e, r))

    # estimator.drift logs "loop closure: …", estimator.vislam "loop closed from keyframe …".
    loops = [t for t, _, who, text in events
             if who == "estimator" and text.startswith(("loop closure", "loop closed"))]
    after_loops = []
    for t_loop in loops:
        samples = [off_reference(t_loop + 0.05 * k) for k in range(int(WINDOW_AFTER_LOOP_S / 0.05) + 1)]
        after_loops.append({"t": t_loop, "mean_m": sum(samples) / len(samples), "max_m": max(samples)})
    deformations = None
    for _, _, who, text in events:
        m = re.match(r"\d+ trajectories, (\d+) deformations", text)
        if who == "anchor" and m:
            deformations = int(m.group(1))

    completed = bool(mission["completed"]) and mission["collisions"] == 0
    cause, detail = None, ""
    contacts = [(t, text) for t, _, who, text in events if who == "sim" and text.startswith("contact with")]
    if not completed and contacts:
        collision_radius = body_radius(run_dir)
        robot_radius = parameter(run_dir, "planner.ompl", "robot_radius_m", 0.35)
        t_c, text = contacts[0]
        point = tuple(float(v) for v in re.search(r"at \(([^)]*)\)", text).group(1).split())
        tree = min(trees, key=lambda tr: math.hypot(tr[0] - point[0], tr[1] - point[1]))
        clearance = min(math.hypot(p[0] - tree[0], p[1] - tree[1]) - tree[2]
                        for p in (reference_in_truth(t_c - 0.05 * k) for k in range(0, 41)))
        off = max(off_reference(t_c - 0.05 * k) for k in range(0, 21))
        recent_loop = any(0 <= t_c - t_l <= AFTER_CORRECTION_S for t_l in loops)
        detail = (f"contact at {t_c:.1f} s, reference clearance to the trunk {clearance:.2f} m, "
                  f"drone {off:.2f} m off its reference")
        if clearance < collision_radius:
            cause = "through_trunk"
        elif clearance < robot_radius:
            cause = "margin_lost"
        else:
            cause = "tracking"
        if recent_loop:
            cause += "_after_correction"
    elif not completed:
        last_goal = max([t for t, _, who, text in events if who == "mission" and "reached" in text], default=0.0)
        since = [text for t, _, who, text in events if who == "planner" and t >= last_goal]
        if any("start not in known free space" in text for text in since):
            cause = "start_blocked"
        elif any("turning towards it" in text or "no_solution" in text or "failed" in text for text in since):
            cause = "goal_unreachable"
        else:
            cause = "timeout_other"
        detail = mission.get("ended", "")
    return {"run": os.path.basename(os.path.normpath(run_dir)), "completed": completed,
            "collisions": mission["collisions"], "goals": f"{mission['goals_reached']}/{mission['goals_total']}",
            "cause": cause, "detail": detail, "speed_max": metrics["speed"]["max"],
            "speed_mean": metrics["speed"]["mean"], "loop_closures": after_loops, "deformations": deformations}


def main(argv):
    if not argv:
        sys.exit(__doc__)
    for run_dir in argv:
        print(json.dumps(diagnose(run_dir)))
    return 0
