#!/usr/bin/python3
"""Plot a dlmfd study: error against wall time on log-log axes, one panel per metric, one curve
per option family, the family's observed order of convergence in the legend.

usage: scripts/plot_study.py STUDY_DIR [-o STUDY_DIR/study.png]
STUDY_DIR holds study.csv and orders.csv, written by `dlmfd study` (which calls this script).
The orders are read from orders.csv (computed by dlmfd: least-squares slope of log error
against log p over the family's runs, its reference run excluded), not recomputed here.
Needs Debian's python3-matplotlib (installed by scripts/setup); run it with /usr/bin/python3.
Exit code 3 if matplotlib is missing.
"""
import argparse
import csv
import math
import os
import sys


def number(s):
    try:
        x = float(s)
    except (TypeError, ValueError):
        return None
    return x if math.isfinite(x) else None


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("-o", "--output", default="")
    a = ap.parse_args()
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        print(f"plot_study: matplotlib is missing ({e}); install python3-matplotlib", file=sys.stderr)
        sys.exit(3)
    try:
        with open(os.path.join(a.dir, "study.csv")) as f:
            rows = list(csv.DictReader(f))
        with open(os.path.join(a.dir, "orders.csv")) as f:
            orders = list(csv.DictReader(f))
    except OSError as e:
        sys.exit(f"plot_study: {e}")
    if not rows:
        sys.exit("plot_study: study.csv has no runs")
    metrics = [c[: -len("_error")] for c in rows[0] if c.endswith("_error")]
    reference = {}
    for o in orders:
        reference[o["metric"]] = o["reference"]
    families = []
    for r in rows:
        if r["family"] not in families and r["family"] != "reference":
            families.append(r["family"])

    n = len(metrics)
    cols = min(n, 2)
    nrows = (n + cols - 1) // cols
    fig, axes = plt.subplots(nrows, cols, figsize=(6.4 * cols, 4.6 * nrows), squeeze=False)
    markers = "osD^v<>ph*"
    for ax, m in zip(axes.flat, metrics):
        plotted = False
        for k, fam in enumerate(families):
            pts = []
            for r in rows:
                if r["family"] != fam or r["status"] != "done":
                    continue
                w, e = number(r["wall_seconds"]), number(r[m + "_error"])
                if w is None or e is None or e <= 0.0 or w <= 0.0:
                    continue  # the reference run itself (error 0), failed or not evaluated
                pts.append((w, e))
            if not pts:
                continue
            # joined in the family's order (coarse to fine), not by wall time: on a loaded
            # machine a finer run may happen to finish faster
            label = fam
            for o in orders:
                if o["family"] == fam and o["metric"] == m:
                    order = number(o["order"])
                    if order is not None:
                        label += f": order {order:.2f} in {o['parameter']}"
            ax.loglog([p[0] for p in pts], [p[1] for p in pts], "-" + markers[k % len(markers)],
                      color=f"C{k % 10}", label=label)
            plotted = True
        ax.set_xlabel("wall time per run (s)")
        ax.set_ylabel("error")
        ax.set_title(f"{m} (reference: {reference.get(m, '?')})", fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
        if plotted:
            ax.legend(fontsize=8)
    for ax in list(axes.flat)[n:]:
        ax.set_visible(False)
    fig.tight_layout()
    out = a.output or os.path.join(a.dir, "study.png")
    fig.savefig(out, dpi=110)
    print(f"plot_study: wrote {out}")


if __name__ == "__main__":
    main()
