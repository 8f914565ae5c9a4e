#!/usr/bin/env python3
"""Real-data inputs for scripts/accuracy-suite.

  accuracy_real.py mulran-pair SCAN.csv OUT_DIR [ROWS]

Writes OUT_DIR/a.csv (the real MulRan CIR204 scan as it is) and OUT_DIR/b.csv (the same scan
250 ms later with its bins moved ROWS azimuths on, default 6 = 5.4 deg: the sensor turned
clockwise by that much, standing still), and OUT_DIR/truth_tum.txt, the two poses at the scans'
mid-sweep times. The data stay outside the repository; this only rearranges them.
"""
import math
import os
import sys


def mulran_pair(scan, out, rows):
    lines = [l.rstrip("\n").split(",") for l in open(scan) if l.strip()]
    n = len(lines)
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "a.csv"), "w") as a:
        a.writelines(",".join(l) + "\n" for l in lines)
    shift_ns = 250_000_000
    with open(os.path.join(out, "b.csv"), "w") as b:
        for i, l in enumerate(lines):
            src = lines[(i - rows) % n]  # row i of b shows what row i - rows of a showed
            b.write(",".join([str(int(l[0]) + shift_ns)] + l[1:4] + src[4:]) + "\n")
    first, last = int(lines[0][0]), int(lines[-1][0])
    mid = first + (last - first) // 2
    # A target seen at row i in a is seen at row i + rows in b: at a larger counter-clockwise
    # angle, so the sensor turned clockwise (negative yaw) by rows azimuth steps.
    yaw = -rows * 2.0 * math.pi / n
    with open(os.path.join(out, "truth_tum.txt"), "w") as t:
        t.write("# t x y z qx qy qz qw  (MulRan scan and its rotated copy)\n")
        t.write(f"{mid // 10**9}.{mid % 10**9:09d} 0 0 0 0 0 0 1\n")
        mid += shift_ns
        t.write(f"{mid // 10**9}.{mid % 10**9:09d} 0 0 0 0 0 {math.sin(yaw / 2):.12f} {math.cos(yaw / 2):.12f}\n")


if __name__ == "__main__":
    if len(sys.argv) < 4 or sys.argv[1] != "mulran-pair":
        sys.exit(__doc__)
    mulran_pair(sys.argv[2], sys.argv[3], int(sys.argv[4]) if len(sys.argv) > 4 else 6)
