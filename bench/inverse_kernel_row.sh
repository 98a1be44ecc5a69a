#!/bin/sh
# Rows of bench/run-all.sh for the inverse kernels (no text I/O): set-up and
# image + height -> ground on 1,000,000 points of the WorldView-3 RPC of
# ../shared/data, rfm's batch solver against GDAL's RPC transformer in one
# process, interleaved pairs, thread CPU time (bench/transform_bench.cpp).
# GDAL runs at the loosest RPC_PIXEL_ERROR_THRESHOLD that keeps every point
# within 1e-6 px; rfm at a 1e-6 px tolerance (equal accuracy) and at its
# default 1e-9 px. The wall-time column is empty: both sides are timed by CPU.
#   bench/inverse_kernel_row.sh [BUILD_DIR] [PAIRS]
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
pairs=${2:-3}
model=$here/../../shared/data/rpc/shareloc/wv3_20.NTF
"$build/bench/transform_bench" "$model" 1000000 "$pairs" | python3 -c '
import re, sys
text = sys.stdin.read()
setup = re.search(r"set-up: rfm ImageToGround ([\d.]+) ms, GDAL RPC transformer ([\d.]+) ms", text)
print(f"| inverse set-up (one transformer) | {setup.group(1)} ms | {setup.group(2)} ms | - | "
      f"{float(setup.group(2)) / float(setup.group(1)):.2f} (medians) | rfm fits its start polynomial |")
blocks = re.findall(r"rfm  tolerance (\S+)\s+([\d.]+) ns/point  max (\S+) px.*\n"
                    r"  GDAL threshold (\S+)\s+([\d.]+) ns/point  max (\S+) px.*\n"
                    r"  ratio GDAL/rfm .*: min/median/max ([\d.]+) / ([\d.]+) / ([\d.]+)x", text)
for tol, ours, ours_px, thr, peer, peer_px, lo, med, hi in blocks:
    print(f"| inverse kernel 1e6 points, rfm at {tol} px | {ours} ns/pt | {peer} ns/pt | - | "
          f"{lo}/{med}/{hi} | max residual: rfm {ours_px} px, GDAL (threshold {thr}) {peer_px} px |")
'
