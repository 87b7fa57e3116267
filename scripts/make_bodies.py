#!/usr/bin/env python3
"""Writes a body file (a scene's `particles.file`, read by io/SceneConfig.cpp) of disks.

Header `id,shape,x,y,radius,density`: one row per disk, ids 0, 1, 2, ... in row order (the
body ids of the run). Units are CGS (cm, g/cm^3).

  lattice  nx x ny disks on a square lattice: centres origin + spacing (i, j), i < nx, j < ny;
           the spacing must be >= 2 radius (touching disks are allowed).
  random   n disks at random, non-overlapping, inside a box: every disk keeps at least `gap`
           from every other disk and from the sides of the box (random sequential addition,
           uniform centres, reproducible by seed; it jams near an area fraction of 0.55 with
           gap = 0, and fails saying how many disks it placed).

Usage:
  /usr/bin/python3 scripts/make_bodies.py lattice OUT.csv --nx NX --ny NY --spacing S
      --origin X0 Y0 --radius R [--density RHO]
  /usr/bin/python3 scripts/make_bodies.py random OUT.csv --n N --radius R --box X0 Y0 X1 Y1
      [--gap G] [--seed SEED] [--density RHO]

Examples:
  # 1,000 disks r = 0.04, rho_s = 1.1, 40 x 25 at spacing 0.1 cm in a 4 x 8 cm box: centres
  # x = 0.05 ... 3.95, y = 5.45 ... 7.85 (the disks fill the band 5.4 <= y <= 7.9)
  /usr/bin/python3 scripts/make_bodies.py lattice lattice_1000.csv --nx 40 --ny 25 \\
      --spacing 0.1 --origin 0.05 5.45 --radius 0.04 --density 1.1
  # 100 disks r = 0.05 anywhere in a 2 x 4 cm box, at least 0.02 cm apart and from the walls
  /usr/bin/python3 scripts/make_bodies.py random settling_100.csv --n 100 --radius 0.05 \\
      --box 0 0 2 4 --gap 0.02 --seed 1 --density 1.1
"""
import argparse
import sys

import numpy as np


def lattice(nx, ny, spacing, origin, radius):
    """Centres of an nx x ny square lattice, row by row from `origin` (x fastest)."""
    if nx < 1 or ny < 1:
        sys.exit("make_bodies: nx and ny must be >= 1")
    if spacing < 2 * radius:
        sys.exit(f"make_bodies: spacing {spacing} < 2 radius = {2 * radius}: the disks overlap")
    j, i = np.mgrid[0:ny, 0:nx]
    return np.column_stack([origin[0] + spacing * i.ravel(), origin[1] + spacing * j.ravel()])


def random_packing(n, radius, gap, box, seed, max_tries=1000000):
    """n centres, uniform in the box shrunk by radius + gap, kept 2 radius + gap apart."""
    x0, y0, x1, y1 = box
    lo = np.array([x0, y0]) + radius + gap
    hi = np.array([x1, y1]) - radius - gap
    if np.any(hi < lo):
        sys.exit(f"make_bodies: the box {box} cannot hold a disk of radius {radius} with gap {gap}")
    rng = np.random.default_rng(seed)
    min_d2 = (2 * radius + gap) ** 2
    centres = np.empty((n, 2))
    placed = 0
    for _ in range(max_tries):
        if placed == n:
            break
        c = lo + (hi - lo) * rng.random(2)
        if placed == 0 or np.min(np.sum((centres[:placed] - c) ** 2, axis=1)) >= min_d2:
            centres[placed] = c
            placed += 1
    if placed < n:
        sys.exit(f"make_bodies: placed {placed} of {n} disks in {max_tries} tries; use a larger "
                 "box, a smaller radius or gap, or a lattice")
    return centres


def write(path, centres, radius, density):
    with open(path, "w") as f:
        f.write("id,shape,x,y,radius,density\n")
        for k, (x, y) in enumerate(centres):
            f.write(f"{k},disk,{x:.10g},{y:.10g},{radius:.10g},{density:.10g}\n")


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = p.add_subparsers(dest="layout", required=True)
    a = sub.add_parser("lattice", help="square lattice")
    a.add_argument("--nx", type=int, required=True, help="disks along x")
    a.add_argument("--ny", type=int, required=True, help="disks along y")
    a.add_argument("--spacing", type=float, required=True, help="centre spacing, cm")
    a.add_argument("--origin", type=float, nargs=2, required=True, metavar=("X0", "Y0"),
                   help="centre of the first disk, cm")
    b = sub.add_parser("random", help="random non-overlapping packing in a box")
    b.add_argument("--n", type=int, required=True, help="number of disks")
    b.add_argument("--box", type=float, nargs=4, required=True, metavar=("X0", "Y0", "X1", "Y1"),
                   help="the box the disks lie in, cm")
    b.add_argument("--gap", type=float, default=0.0, help="smallest gap, cm (default 0)")
    b.add_argument("--seed", type=int, default=1, help="random seed (default 1)")
    for q in (a, b):
        q.add_argument("out", help="CSV file to write")
        q.add_argument("--radius", type=float, required=True, help="disk radius, cm")
        q.add_argument("--density", type=float, default=1.01,
                       help="rho_s, g/cm^3 (default 1.01, an inline body's default)")
    args = p.parse_args()
    if args.radius <= 0:
        sys.exit("make_bodies: the radius must be > 0")
    if args.layout == "lattice":
        centres = lattice(args.nx, args.ny, args.spacing, args.origin, args.radius)
    else:
        centres = random_packing(args.n, args.radius, args.gap, args.box, args.seed)
    write(args.out, centres, args.radius, args.density)
    print(f"make_bodies: {len(centres)} disks -> {args.out}")


if __name__ == "__main__":
    main()
