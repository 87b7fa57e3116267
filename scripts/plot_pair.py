#!/usr/bin/python3
"""Chaining against drafting-kissing-tumbling for a two-disk dlmfd run (particles.csv):
the angle of the line of centres from the vertical and the surface gap against time, several
runs overlaid, and a Markdown table of the measures (docs/validation.md):
  angle   theta = atan2(|x_up - x_low|, y_up - y_low) in degrees: 0 = one above the other
          (a chain), 90 = side by side (tumbled); > 90 = the bodies have swapped heights
  gap     |x_up - x_low| - 2 r, the surface gap (cm)
  contact first time the gap is below --contact (default 0.02 cm, about the collision range)
The upper body is body 0 at t = 0.

usage: scripts/plot_pair.py RUN_DIR... -o PNG [--labels A,B] [--radius 0.1] [--contact 0.02]
"""
import argparse
import csv
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(run_dir, radius):
    by = {}
    with open(os.path.join(run_dir, "particles.csv")) as f:
        for r in csv.DictReader(f):
            by.setdefault(float(r["t"]), {})[int(r["id"])] = r
    times = sorted(by)
    t, angle, gap = [], [], []
    for s in times:
        up, low = by[s][0], by[s][1]
        dx = float(up["x"]) - float(low["x"])
        dy = float(up["y"]) - float(low["y"])
        t.append(s)
        angle.append(math.degrees(math.atan2(abs(dx), dy)))
        gap.append(math.hypot(dx, dy) - 2 * radius)
    return t, angle, gap


def measures(t, angle, gap, contact):
    i_contact = next((i for i, g in enumerate(gap) if g < contact), None)
    after = range(i_contact, len(t)) if i_contact is not None else range(0)
    return {
        "contact": t[i_contact] if i_contact is not None else None,
        "min_gap": min(gap),
        "max_angle": max(angle),
        "max_angle_after_contact": max((angle[i] for i in after), default=None),
        "final_angle": angle[-1],
        "final_gap": gap[-1],
        "end": t[-1],
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--labels", default="")
    ap.add_argument("--radius", type=float, default=0.1)
    ap.add_argument("--contact", type=float, default=0.02)
    a = ap.parse_args()
    labels = a.labels.split(",") if a.labels else [os.path.basename(r.rstrip("/")) for r in a.runs]
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4))
    print("| run | first contact (gap < %.3g cm) | min gap (cm) | max angle (deg) | "
          "max angle after contact | angle at end | gap at end | end (s) |" % a.contact)
    print("|---|---|---|---|---|---|---|---|")
    for run, label in zip(a.runs, labels):
        t, angle, gap = read(run, a.radius)
        m = measures(t, angle, gap, a.contact)
        fmt = lambda v, f="%.2f": "never" if v is None else f % v  # noqa: E731
        print("| %s | %s | %.4f | %.1f | %s | %.1f | %.4f | %.1f |" % (
            label, fmt(m["contact"], "%.2f s"), m["min_gap"], m["max_angle"],
            fmt(m["max_angle_after_contact"], "%.1f"), m["final_angle"], m["final_gap"], m["end"]))
        ax1.plot(t, angle, label=label)
        ax2.plot(t, gap, label=label)
    ax1.axhline(90.0, color="grey", lw=0.5, ls="--")
    ax1.set_xlabel("t (s)")
    ax1.set_ylabel("line of centres from vertical (deg)")
    ax1.legend()
    ax2.set_xlabel("t (s)")
    ax2.set_ylabel("surface gap (cm)")
    ax2.set_yscale("log")
    ax2.legend()
    fig.tight_layout()
    fig.savefig(a.output, dpi=110)


if __name__ == "__main__":
    main()
