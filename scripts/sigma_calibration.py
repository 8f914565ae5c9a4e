#!/usr/bin/env python3
"""Are the reported sigmas honest? Reads accuracy-suite results (a preset's folder of replays,
each with scans.csv and poses_tum.txt) and the sequences' ground truth, and compares each
registered scan's error with the sigma it reported (StdX, StdY, StdYaw on the CAN bus).

  scripts/sigma_calibration.py RESULTS SEQUENCES [test|tune|long]

The error is the scan's pose relative to the latest keyframe, estimate against truth, in the
odometry frame's axes; z = error / sigma. For honest sigmas z is standard normal: median |z|
0.67, 68 % within 1, 95 % within 2. The keyframe's own error is in it, so with a window of
several keyframes this reads the sigmas somewhat too small (keyframes.window=1 has no such term).
"""
import csv
import math
import os
import statistics
import sys

from accuracy_report import half_of


def tum(path):
    out = []
    for line in open(path):
        if line.startswith("#") or not line.strip():
            continue
        f = [float(x) for x in line.split()]
        out.append((f[0], f[1], f[2], 2 * math.atan2(f[6], f[7])))
    return out


def wrap(angle):
    return math.atan2(math.sin(angle), math.cos(angle))


def relative(a, b):
    c, s = math.cos(a[3]), math.sin(a[3])
    dx, dy = b[1] - a[1], b[2] - a[2]
    return c * dx + s * dy, -s * dx + c * dy, wrap(b[3] - a[3])


def at(truth, t):  # the truth interpolated at time t
    lo, hi = 0, len(truth) - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        lo, hi = (mid, hi) if truth[mid][0] <= t else (lo, mid)
    a, b = truth[lo], truth[hi]
    w = 0.0 if b[0] == a[0] else min(max((t - a[0]) / (b[0] - a[0]), 0.0), 1.0)
    dyaw = wrap(b[3] - a[3])
    return t, a[1] + w * (b[1] - a[1]), a[2] + w * (b[2] - a[2]), a[3] + w * dyaw


def main():
    results, sequences = sys.argv[1], sys.argv[2]
    half = sys.argv[3] if len(sys.argv) > 3 else ""
    if half not in ("", "test", "tune", "long"):
        sys.exit(f"sigma_calibration: the set must be test, tune or long, not {half!r}")
    z = {"x": [], "y": [], "yaw": []}
    for name in sorted(os.listdir(results)):
        out = os.path.join(results, name)
        if name.startswith("real-") or not os.path.exists(os.path.join(out, "scans.csv")):
            continue
        if half and half_of(name) != {"test": "test", "tune": "tuning", "long": "long"}[half]:
            continue
        table = csv.DictReader(open(os.path.join(out, "scans.csv")))
        if "std_x_m" not in (table.fieldnames or []):
            sys.exit(f"sigma_calibration: {out}/scans.csv has no std_x_m column (replayed before 2026-12-24?)")
        rows = [r for r in table if r["status"] not in ("dropped", "invalid-input")]  # no pose line for those
        truth_file = os.path.join(sequences, name, "gt", "poses_tum.txt")
        if not os.path.exists(truth_file):
            sys.exit(f"sigma_calibration: no ground truth {truth_file} for the replay {out}")
        truth = tum(truth_file)
        estimate = tum(os.path.join(out, "poses_tum.txt"))
        keyframe = None
        for row, pose in zip(rows, estimate):
            if row["status"] in ("ok", "degraded") and keyframe is not None and row["std_x_m"] != "nan":
                e = relative(keyframe, pose)
                g = relative(at(truth, keyframe[0]), at(truth, pose[0]))
                ex, ey, eyaw = e[0] - g[0], e[1] - g[1], e[2] - g[2]
                c, s = math.cos(keyframe[3]), math.sin(keyframe[3])
                sx, sy = float(row["std_x_m"]), float(row["std_y_m"])
                syaw = math.radians(float(row["std_yaw_deg"]))
                if sx > 0 and sy > 0 and syaw > 0:
                    z["x"].append((c * ex - s * ey) / sx)
                    z["y"].append((s * ex + c * ey) / sy)
                    z["yaw"].append(eyaw / syaw)
            if row["new_keyframe"] == "1":
                keyframe = pose
    if not z["x"]:
        sys.exit("sigma_calibration: no registered scans with sigmas found")
    print("| axis | scans | median abs(z) (honest: 0.67) | within 1 sigma (0.68) | within 2 (0.95) | within 3 (0.997) |")
    print("|---|---|---|---|---|---|")
    for axis, values in z.items():
        a = sorted(abs(v) for v in values)
        share = lambda k: sum(v < k for v in a) / len(a)
        print(f"| {axis} | {len(a)} | {statistics.median(a):.2f} | {share(1):.2f} | {share(2):.2f} | {share(3):.2f} |")


if __name__ == "__main__":
    main()
