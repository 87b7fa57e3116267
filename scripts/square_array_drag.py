#!/usr/bin/env python3
"""Settling square arrays of cylinders against Sangani & Acrivos (1982).

Runs configs/square_array_settling.json (one disk in the doubly periodic unit box, creeping
flow, the mixture's weight balanced) for each area fraction c = pi r^2 and prints the
dimensionless drag F / (mu U), F = (rho_s - rho_f) pi r^2 |g| and U the disk's speed relative to
the cell-averaged fluid velocity (Hasimoto 1959), against Sangani & Acrivos (1982, Int. J.
Multiphase Flow 8, Table 1; for c < 0.05 their series 4 pi / (-ln(c)/2 - 0.738 + c - 0.887 c^2
+ 2.039 c^3)). docs/validation.md, "Settling square arrays of cylinders".

Usage: square_array_drag.py [--dlmfd build/dlmfd] [--work DIR] [--set key=value ...] [c ...]
"""
import argparse
import csv
import math
import os
import subprocess

import h5py
import numpy as np

# Sangani & Acrivos (1982) Table 1, square array: F / (mu U) at these area fractions.
TABLE = {0.05: 15.56, 0.1: 24.83, 0.2: 51.53, 0.4: 217.89}


def reference(c):
    if c in TABLE:
        return TABLE[c]
    return 4 * math.pi / (-0.5 * math.log(c) - 0.738 + c - 0.887 * c**2 + 2.039 * c**3)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(here)
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("c", nargs="*", type=float, default=[math.pi * 0.01, 0.1, 0.2, 0.4])
    ap.add_argument("--dlmfd", default=os.path.join(root, "build", "dlmfd"))
    ap.add_argument("--work", default="square_arrays")
    ap.add_argument("--set", action="append", default=[], help="extra scene overrides")
    a = ap.parse_args()
    scene = os.path.join(root, "configs", "square_array_settling.json")
    print("| c | reference | F / (mu U) | error | wall s |")
    print("|---|---|---|---|---|")
    for c in a.c:
        r = math.sqrt(c / math.pi)
        out = os.path.join(a.work, "c%.4f" % c)
        cmd = [a.dlmfd, "run", scene, "--quiet", "--force", "--out", out,
               "--set", "particles.list.0.radius=%.17g" % r, "--set", "output.every=30",
               "--set", 'output.fields=["velocity"]']
        for s in a.set:
            cmd += ["--set", s]
        subprocess.run(cmd, check=True)
        with open(os.path.join(out, "particles.csv")) as f:
            last = list(csv.DictReader(f))[-1]
        with h5py.File(os.path.join(out, "fields.h5")) as f:
            xy = f["mesh/velocity/nodes"][:]
            step = sorted(f["fields"].keys())[-1]
            v = f["fields"][step]["velocity"][:, 1]
        unique = (xy[:, 0] < 1.0 - 1e-9) & (xy[:, 1] < 1.0 - 1e-9)  # periodic images once
        mean_v = float(np.mean(v[unique]))  # uniform lumped mass on the periodic mesh
        with open(os.path.join(out, "run.json")) as f:
            import json
            run = json.load(f)
        eta = run["scene"]["fluid"]["viscosity"]
        rho_f = run["scene"]["fluid"]["density"]
        rho_s = run["scene"]["particles"]["list"][0]["density"]
        g = math.hypot(*run["scene"]["gravity"])
        force = (rho_s - rho_f) * math.pi * r * r * g
        drag = force / (eta * abs(float(last["v"]) - mean_v))
        ref = reference(c)
        print("| %.4f | %.2f | %.3f | %+.2f %% | %.0f |" %
              (c, ref, drag, 100 * (drag / ref - 1), run["wall_seconds"]), flush=True)


if __name__ == "__main__":
    main()
