#!/usr/bin/python3
"""Positive definiteness of the conformation tensor of an Oldroyd-B dlmfd run: for every output
step in fields.h5 (output.fields containing "conformation"), the smallest eigenvalue of C over
all nodes, the largest tr(C) and the largest polymer stretch tr(C) - 2, as a Markdown table,
then the extremes over the run. C is SPD iff its smaller eigenvalue
  l_min = (Cxx + Cyy)/2 - sqrt(((Cxx - Cyy)/2)^2 + Cxy^2)
is positive.

usage: scripts/conformation_stats.py RUN_DIR [--every 10]
"""
import argparse
import os

import h5py
import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run")
    ap.add_argument("--every", type=int, default=10, help="print every n-th output row")
    a = ap.parse_args()
    h5 = h5py.File(os.path.join(a.run, "fields.h5"), "r")
    groups = sorted(g for g in h5["/fields"] if "conformation" in h5["/fields"][g])
    print("| output step | min eigenvalue of C | max tr(C) |")
    print("|---|---|---|")
    lo, hi = np.inf, 0.0
    for i, g in enumerate(groups):
        c = h5["/fields"][g]["conformation"][()]
        mean = 0.5 * (c[:, 0] + c[:, 2])
        rad = np.hypot(0.5 * (c[:, 0] - c[:, 2]), c[:, 1])
        lmin = float((mean - rad).min())
        tr = float((c[:, 0] + c[:, 2]).max())
        lo, hi = min(lo, lmin), max(hi, tr)
        if i % a.every == 0 or i == len(groups) - 1:
            print("| %s | %.4g | %.4g |" % (g, lmin, tr))
    print("\nover %d outputs: min eigenvalue %.4g, max tr(C) %.4g, SPD: %s"
          % (len(groups), lo, hi, "yes" if lo > 0 else "NO"))


if __name__ == "__main__":
    main()
