"""The loop closures of one flight, checked against the ground truth.

estimator.vislam logs every loop it closes with the two keyframes' times and the motion
it measured between them (the current body frame in the revisited one). A loop is true
when that motion agrees with the truth's motion between the same instants; a false
loop (another place taken for this one) errs by metres or by the place's whole heading.
"""
import bisect
import math
import re

# A loop whose measured motion errs by more than this is another place, not an imprecise
# pose: true loops of the 320×240 rig err by up to ~0.25 m and ~2° (its tests).
FALSE_POSITION_M = 1.0
FALSE_YAW_DEG = 5.0

LOOP_LINE = re.compile(
    r"estimator: loop closed from keyframe \d+ \(t ([-0-9.e+]+) s\) to \d+ \(t ([-0-9.e+]+) s\), "
    r"measured motion \[([-0-9.e+]+) ([-0-9.e+]+) ([-0-9.e+]+)\] m, yaw ([-0-9.e+]+) deg")


def read_poses(path):
    """TUM rows as (t, position, quaternion x y z w)."""
    rows = []
    with open(path) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            v = [float(x) for x in line.split()[:8]]
            rows.append((v[0], v[1:4], v[4:8]))
    return rows


def rotation(q):
    x, y, z, w = q
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]


def nearest(rows, times, t):
    i = bisect.bisect_left(times, t)
    if i >= len(rows) or (i > 0 and t - times[i - 1] < times[i] - t):
        i -= 1
    return rows[i]


def yaw_of(R):
    return math.degrees(math.atan2(R[1][0], R[0][0]))


def true_motion(rows, times, t_old, t_new):
    """The truth's body at t_new in its body at t_old: position and yaw [deg]."""
    _, p_old, q_old = nearest(rows, times, t_old)
    _, p_new, q_new = nearest(rows, times, t_new)
    R_old, R_new = rotation(q_old), rotation(q_new)
    d = [b - a for a, b in zip(p_old, p_new)]
    position = [sum(R_old[r][c] * d[r] for r in range(3)) for c in range(3)]  # R_oldᵀ d
    relative = [[sum(R_old[k][r] * R_new[k][c] for k in range(3)) for c in range(3)] for r in range(3)]
    return position, yaw_of(relative)


def evaluate(log_path, truth_path):
    """{"closed", "false", "max_error_m", "max_error_deg"} of the loops the log reports."""
    rows = read_poses(truth_path)
    times = [r[0] for r in rows]
    closed = false = 0
    worst_m = worst_deg = 0.0
    with open(log_path, errors="replace") as f:
        for line in f:
            m = LOOP_LINE.search(line)
            if not m or not rows:
                continue
            t_new, t_old, x, y, z, yaw = (float(v) for v in m.groups())
            position, true_yaw = true_motion(rows, times, t_old, t_new)
            error_m = math.dist(position, (x, y, z))
            error_deg = abs((yaw - true_yaw + 180) % 360 - 180)
            closed += 1
            false += error_m > FALSE_POSITION_M or error_deg > FALSE_YAW_DEG
            worst_m, worst_deg = max(worst_m, error_m), max(worst_deg, error_deg)
    return {"closed": closed, "false": false, "max_error_m": round(worst_m, 4), "max_error_deg": round(worst_deg, 3),
            "false_if_error_above": {"m": FALSE_POSITION_M, "deg": FALSE_YAW_DEG}}
