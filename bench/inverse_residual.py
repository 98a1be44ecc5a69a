#!/usr/bin/env python3
"""Helper of bench/inverse_row.sh: runs both inverse commands once, then maps
the first 2,000 results of each back with rfm eval (forward) and prints each
side's largest distance, in pixels, from the input point."""
import math
import subprocess
import sys

build, model, pts, ours, peer = sys.argv[1:6]
subprocess.run(ours, shell=True, check=True)
subprocess.run(peer, shell=True, check=True)
work = ours.rsplit("> ", 1)[1].rsplit("/", 1)[0]
inputs = [l.split() for l in open(pts)][:2000]


def worst(out):
    ground = [l.split() for l in open(out)][:2000]
    text = "".join(f"{g[0]} {g[1]} {p[2]}\n" for g, p in zip(ground, inputs))
    back = subprocess.run([f"{build}/converter/rfm", "eval", model], input=text, text=True,
                          capture_output=True, check=True).stdout.split("\n")
    w = 0.0
    for b, p in zip(back, inputs):
        c = b.split()
        w = max(w, math.hypot(float(c[0]) - float(p[0]), float(c[1]) - float(p[1])))
    return w


print(f"max residual: rfm {worst(work + '/r.txt'):.2g} px, GDAL {worst(work + '/g.txt'):.2g} px")
