#!/usr/bin/env python3
"""Writes the body files of the stability suite's 100-disk scenes (configs/stability/).

Ten staggered rows of ten disks on a triangular lattice (centre spacing s along a row and
s sin 60 deg between rows, odd rows shifted by s/2, so every neighbour gap is s - 2r), rho_s = 1.5,
first row at y = 2.4 cm, centred across the 2 cm wide box:
  packed_100.csv        r = 0.08 cm, s = 0.18 cm: gaps 0.02 cm, inside the safety range 1.5 h
                        = 0.047 cm of the scene (h = 1/32), so the repulsion acts at t = 0;
  packed_100_apart.csv  r = 0.07 cm, s = 0.19 cm: gaps 0.05 cm, just outside that range.
Usage: /usr/bin/python3 scripts/stability_packed_disks.py [OUT_DIR]
"""
import math
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
out_dir = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "configs", "stability")
for name, r, s in [("packed_100.csv", 0.08, 0.18), ("packed_100_apart.csv", 0.07, 0.19)]:
    x0 = (2.0 - 9.5 * s) / 2.0
    with open(os.path.join(out_dir, name), "w") as f:
        f.write("id,shape,x,y,radius,density\n")
        for row in range(10):
            for col in range(10):
                x = x0 + s * col + (s / 2 if row % 2 else 0.0)
                y = 2.4 + s * math.sin(math.pi / 3) * row
                f.write(f"{10 * row + col},disk,{x:.6f},{y:.6f},{r},1.5\n")
