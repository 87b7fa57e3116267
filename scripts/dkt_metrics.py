#!/usr/bin/python3
"""Drafting-kissing-tumbling metrics of a two-particle dlmfd run (particles.csv), as a
Markdown table row. Definitions (docs/validation.md):
  kissing time   first local minimum of the surface gap (the end of drafting) once the gap has
                 closed to half its initial value (so that round-off while the pair starts
                 from rest is not taken for one), and that gap
  tumbling time  first time the line of centres passes horizontal (90 deg from vertical)
  peak speed     largest |v| of either particle
  terminal speed mean |v| of each particle over the last 0.5 s

usage: scripts/dkt_metrics.py RUN_DIR [--radius 0.1] [--label A]
"""
import argparse
import csv
import math
import os


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run")
    ap.add_argument("--radius", type=float, default=0.1)
    ap.add_argument("--label", default="")
    a = ap.parse_args()
    by = {}
    with open(os.path.join(a.run, "particles.csv")) as f:
        for r in csv.DictReader(f):
            by.setdefault(float(r["t"]), {})[int(r["id"])] = r
    times = sorted(by)
    kiss = tumble = None
    kiss_gap = 0.0
    peak = 0.0
    gaps = []
    for t in times:
        p, q = by[t][0], by[t][1]
        dx, dy = float(p["x"]) - float(q["x"]), float(p["y"]) - float(q["y"])
        gaps.append(math.hypot(dx, dy) - 2 * a.radius)
        if (kiss is None and len(gaps) >= 3 and gaps[-2] < gaps[-3] and gaps[-2] <= gaps[-1]
                and gaps[-2] < 0.5 * gaps[0]):
            kiss, kiss_gap = times[len(gaps) - 2], gaps[-2]
        if tumble is None and abs(math.degrees(math.atan2(dx, dy))) >= 90.0:
            tumble = t
        peak = max(peak, abs(float(p["v"])), abs(float(q["v"])))
    t_end = times[-1]
    late = [t for t in times if t >= t_end - 0.5]
    term = [sum(abs(float(by[t][k]["v"])) for t in late) / len(late) for k in (0, 1)]
    fmt = lambda x: "-" if x is None else f"{x:.2f}"
    print(f"| {a.label} | {fmt(kiss)} ({kiss_gap:.4f} cm) | {fmt(tumble)} | {peak:.3f} | "
          f"{term[0]:.3f} / {term[1]:.3f} |")


if __name__ == "__main__":
    main()
