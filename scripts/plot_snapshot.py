#!/usr/bin/python3
"""Snapshot of a dlmfd run: the bodies at one output time over a field of fields.h5, the way
the seed's Fig. 4 shows particle positions (several times side by side).
  field "conformation": tr(C) - 2 = (lambda_r / eta_p) tr(tau_p), the polymer stretch
                        (Oldroyd-B runs with output.fields containing "conformation")
  field "speed":        |u| (cm/s)
  field "none":         bodies only
Times are the nearest output steps (step = t / dt, the /fields/NNNNNN groups).

usage: scripts/plot_snapshot.py RUN_DIR -o PNG [--times 0,20] [--field conformation] [--scene S]
"""
import argparse
import csv
import json
import math
import os

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.colors as colors  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.tri as mtri  # noqa: E402
from matplotlib.patches import Circle, Ellipse, Polygon  # noqa: E402


def polygon_outline(xy, x, y, theta):
    """World vertices of a polygon body: shoelace centroid (Bourke 1988) moved to (x, y)."""
    v = list(zip(xy[0::2], xy[1::2]))
    a = cx = cy = 0.0
    for (x0, y0), (x1, y1) in zip(v, v[1:] + v[:1]):
        c = x0 * y1 - x1 * y0
        a += c / 2
        cx += (x0 + x1) * c
        cy += (y0 + y1) * c
    cx, cy = cx / (6 * a), cy / (6 * a)
    ct, st = math.cos(theta), math.sin(theta)
    return [(x + ct * (px - cx) - st * (py - cy), y + st * (px - cx) + ct * (py - cy))
            for px, py in v]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--times", default="")
    ap.add_argument("--field", default="conformation", choices=["conformation", "speed", "none"])
    ap.add_argument("--title", default="")
    ap.add_argument("--scene", default="", help="scene file, while run.json is not yet written")
    a = ap.parse_args()
    if a.scene:
        scene = json.load(open(a.scene))
        scene["time"].setdefault("start", 0.0)
    else:
        scene = json.load(open(os.path.join(a.run, "run.json")))["scene"]
    dt = scene["time"]["dt"]
    lx, ly = scene["domain"]["lx"], scene["domain"]["ly"]
    rows = {}
    with open(os.path.join(a.run, "particles.csv")) as f:
        for r in csv.DictReader(f):
            rows.setdefault(float(r["t"]), []).append(r)
    out_times = sorted(rows)
    wanted = [float(s) for s in a.times.split(",")] if a.times else [out_times[0], out_times[-1]]
    if "list" in scene["particles"]:
        bodies = scene["particles"]["list"]
    else:  # a body file (particles.file), relative to the scene file
        if not a.scene:
            raise SystemExit("plot_snapshot: bodies from particles.file: give --scene SCENE.json")
        path = os.path.join(os.path.dirname(a.scene), scene["particles"]["file"])
        with open(path) as f:
            bodies = [{k: v if k == "shape" else [float(w) for w in v.split()] if k == "vertices"
                       else float(v) for k, v in r.items() if k != "id"}
                      for r in csv.DictReader(f)]
        for b in bodies:
            b.setdefault("shape", "disk")
    h5 = h5py.File(os.path.join(a.run, "fields.h5"), "r")
    nodes = h5["/mesh/velocity/nodes"][()]
    tri = mtri.Triangulation(nodes[:, 0], nodes[:, 1], h5["/mesh/velocity/triangles"][()])
    fig, axes = plt.subplots(1, len(wanted), figsize=(2.2 * len(wanted) + 1.0, 7.5), squeeze=False)
    for ax, tw in zip(axes[0], wanted):
        t = min(out_times, key=lambda s: abs(s - tw))
        group = "/fields/%06d" % round((t - scene["time"]["start"]) / dt)
        if a.field != "none" and group in h5:
            if a.field == "conformation":
                c = h5[group + "/conformation"][()]
                v = c[:, 0] + c[:, 2] - 2.0
                m = ax.tripcolor(tri, v, shading="gouraud", cmap="magma_r",
                                 norm=colors.SymLogNorm(linthresh=0.1, vmin=0, vmax=max(v.max(), 1)))
                label = "tr(C) - 2"
            else:
                u = h5[group + "/velocity"][()]
                m = ax.tripcolor(tri, (u[:, 0] ** 2 + u[:, 1] ** 2) ** 0.5, shading="gouraud",
                                 cmap="viridis")
                label = "|u| (cm/s)"
            fig.colorbar(m, ax=ax, fraction=0.08, pad=0.02, label=label)
        for r in rows[t]:
            b = bodies[int(r["id"])]
            x, y = float(r["x"]), float(r["y"])
            th = float(r["theta"])
            if b["shape"] == "disk":
                ax.add_patch(Circle((x, y), b["radius"], fc="white", ec="black", lw=0.8))
            elif b["shape"] == "ellipse":
                ax.add_patch(Ellipse((x, y), 2 * b["semi_major"], 2 * b["semi_minor"],
                                     angle=math.degrees(th), fc="white", ec="black", lw=0.8))
            else:  # polygon: vertices about their centroid (the body centre), rotated by theta
                ax.add_patch(Polygon(polygon_outline(b["vertices"], x, y, th), closed=True,
                                     fc="white", ec="black", lw=0.8))
        ax.set_xlim(0, lx)
        ax.set_ylim(0, ly)
        ax.set_aspect("equal")
        ax.set_title("t = %.4g s" % t)
    if a.title:
        fig.suptitle(a.title)
    fig.tight_layout()
    fig.savefig(a.output, dpi=110)


if __name__ == "__main__":
    main()
