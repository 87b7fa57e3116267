#!/usr/bin/python3
"""Chaining of disks in a dlmfd run (particles.csv), at chosen output times: every pair of
disks whose surface gap is below --gap (default one diameter) is a neighbour pair; for each
its line of centres' angle from the vertical (0 = one above the other, 90 = side by side).
Chains (Joseph & Liu 1993; Huang et al. 1998) show as neighbour pairs near 0 deg; a random
isotropic arrangement would have a mean angle of 45 deg (angles uniform in [0, 90]).

usage: scripts/chain_metrics.py RUN_DIR [--times 0,20] [--radius 0.1] [--gap 0.2]
"""
import argparse
import csv
import math
import os


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run")
    ap.add_argument("--times", default="")
    ap.add_argument("--radius", type=float, default=0.1)
    ap.add_argument("--gap", type=float, default=0.2)
    a = ap.parse_args()
    rows = {}
    with open(os.path.join(a.run, "particles.csv")) as f:
        for r in csv.DictReader(f):
            rows.setdefault(float(r["t"]), []).append((float(r["x"]), float(r["y"])))
    times = sorted(rows)
    wanted = [float(s) for s in a.times.split(",")] if a.times else [times[0], times[-1]]
    print("| t (s) | neighbour pairs (gap < %.3g cm) | mean angle from vertical (deg) | "
          "pairs within 30 deg of vertical | smallest gap (cm) |" % a.gap)
    print("|---|---|---|---|---|")
    for tw in wanted:
        t = min(times, key=lambda s: abs(s - tw))
        p = rows[t]
        angles, small = [], math.inf
        for i in range(len(p)):
            for j in range(i + 1, len(p)):
                dx, dy = p[i][0] - p[j][0], p[i][1] - p[j][1]
                gap = math.hypot(dx, dy) - 2 * a.radius
                small = min(small, gap)
                if gap < a.gap:
                    angles.append(math.degrees(math.atan2(abs(dx), abs(dy))))
        mean = sum(angles) / len(angles) if angles else float("nan")
        print("| %.4g | %d | %.1f | %d | %.4f |" % (
            t, len(angles), mean, sum(1 for x in angles if x < 30.0), small))


if __name__ == "__main__":
    main()
