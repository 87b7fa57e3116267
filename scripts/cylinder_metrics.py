#!/usr/bin/python3
"""Drag and lift coefficients and Strouhal number of a fixed body from a run's particles.csv
(the Schaefer & Turek 1996 benchmarks 2D-1 and 2D-2, configs/cylinder_2d1.json, cylinder_2d2.json).

C_D = 2 F_x / (rho U^2 D), C_L = 2 F_y / (rho U^2 D), U the mean inflow speed, D the diameter;
F the fluid's force on the body (particles.csv columns fx, fy: dyn/cm). Over the window
[t0, t1]: mean, max and min of each, and the Strouhal number f D / U with f the mean frequency
of the lift's upward crossings of its mean (linear interpolation between output times).

usage: scripts/cylinder_metrics.py RUN [--from T0] [--to T1] [--u-mean U] [--diameter D]
       [--density RHO] [--id K]   (defaults: the 2D-2 window 5 ... 8 s, U = 1, D = 0.1, rho = 1)
"""
import argparse
import csv
import os

import numpy as np


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run")
    ap.add_argument("--from", dest="t0", type=float, default=5.0)
    ap.add_argument("--to", dest="t1", type=float, default=8.0)
    ap.add_argument("--u-mean", type=float, default=1.0)
    ap.add_argument("--diameter", type=float, default=0.1)
    ap.add_argument("--density", type=float, default=1.0)
    ap.add_argument("--id", type=int, default=0)
    a = ap.parse_args()
    rows = [r for r in csv.DictReader(open(os.path.join(a.run, "particles.csv")))
            if int(r["id"]) == a.id and a.t0 <= float(r["t"]) <= a.t1]
    if len(rows) < 3:
        raise SystemExit(f"{a.run}: fewer than 3 outputs of body {a.id} in [{a.t0}, {a.t1}]")
    t = np.array([float(r["t"]) for r in rows])
    scale = 2.0 / (a.density * a.u_mean**2 * a.diameter)
    cd = scale * np.array([float(r["fx"]) for r in rows])
    cl = scale * np.array([float(r["fy"]) for r in rows])
    print(f"{a.run}: {len(t)} outputs over t = {t[0]:.4g} ... {t[-1]:.4g} s")
    print(f"  C_D mean {cd.mean():.4f}  max {cd.max():.4f}  min {cd.min():.4f}")
    print(f"  C_L mean {cl.mean():.4f}  max {cl.max():.4f}  min {cl.min():.4f}")
    d = cl - cl.mean()
    up = np.nonzero((d[:-1] < 0.0) & (d[1:] >= 0.0))[0]
    crossings = t[up] - d[up] * (t[up + 1] - t[up]) / (d[up + 1] - d[up])
    if len(crossings) >= 2:
        f = (len(crossings) - 1) / (crossings[-1] - crossings[0])
        print(f"  Strouhal {f * a.diameter / a.u_mean:.4f} ({len(crossings) - 1} lift periods, "
              f"f = {f:.4f} Hz)")
    else:
        print("  Strouhal: fewer than two upward lift crossings (no shedding in the window)")


if __name__ == "__main__":
    main()
