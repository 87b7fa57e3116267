#!/usr/bin/python3
"""Rest and packing of a sedimentation run (issue 14: "until the bed is at rest, kinetic energy
below 1e-6 of the initial potential"; the bed's packing fraction).

Per output time of particles.csv (and fields.h5 where it has the step): the bodies' kinetic
energy sum (m |U|^2 + I omega^2) / 2 (disks: m = rho_s pi r^2, I = m r^2 / 2, per cm of depth),
the fluid's rho_f sum_i |u_i|^2 h^2 / 2 (nodal quadrature on the uniform mesh), their sum over
the initial buoyant potential sum (rho_s - rho_f) pi r^2 |g| (y_k - r) of the bodies above the
floor, the largest body speed, and the bed: its top, the 99th percentile of the disks' tops
(stragglers still falling left out), and the area of the disks below it over the box width
times that height.

usage: scripts/bed_metrics.py SCENE.json RUN_DIR [RUN_DIR ...]   (several: a restarted run)
"""
import csv
import json
import math
import os
import sys

import h5py
import numpy as np


def main():
    scene_path, runs = sys.argv[1], sys.argv[2:]
    scene = json.load(open(scene_path))
    body_file = os.path.join(os.path.dirname(scene_path), scene["particles"]["file"])
    with open(body_file) as f:
        bodies = list(csv.DictReader(f))
    r = np.array([float(b["radius"]) for b in bodies])
    rho_s = np.array([float(b["density"]) for b in bodies])
    rho_f = scene["fluid"]["density"]
    g = abs(scene["gravity"][1])
    h = scene["fluid"]["h"]
    lx = scene["domain"]["lx"]
    mass = rho_s * math.pi * r**2
    inertia = 0.5 * mass * r**2
    potential0 = None
    print("| t (s) | body KE | fluid KE | KE / initial potential | max body speed (cm/s) | "
          "bed top (cm) | packing fraction |")
    print("|---|---|---|---|---|---|---|")
    seen = set()
    for run in runs:
        rows = {}
        with open(os.path.join(run, "particles.csv")) as f:
            for row in csv.DictReader(f):
                rows.setdefault(row["t"], []).append(row)
        fields = h5py.File(os.path.join(run, "fields.h5"), "r")["fields"]
        dt = scene["time"]["dt"]
        for t_key in sorted(rows, key=float):
            t = float(t_key)
            if round(t / dt) in seen:
                continue
            seen.add(round(t / dt))
            rs = sorted(rows[t_key], key=lambda x: int(x["id"]))
            y = np.array([float(x["y"]) for x in rs])
            u = np.array([[float(x["u"]), float(x["v"])] for x in rs])
            w = np.array([float(x["omega"]) for x in rs])
            if potential0 is None:
                potential0 = np.sum((rho_s - rho_f) * math.pi * r**2 * g * (y - r))
            ke_b = 0.5 * np.sum(mass * np.sum(u**2, axis=1) + inertia * w**2)
            step = f"{round(t / dt):06d}"
            ke_f = float("nan")
            if step in fields:
                v = fields[step]["velocity"][()]
                ke_f = 0.5 * rho_f * np.sum(v**2) * h * h
            top = np.percentile(y + r, 99.0)
            fraction = np.sum(math.pi * r[y + r <= top] ** 2) / (lx * top)
            print(f"| {t:.2f} | {ke_b:.3e} | {ke_f:.3e} | {(ke_b + ke_f) / potential0:.2e} | "
                  f"{np.max(np.hypot(u[:, 0], u[:, 1])):.3g} | {top:.3f} | {fraction:.3f} |")


if __name__ == "__main__":
    main()
