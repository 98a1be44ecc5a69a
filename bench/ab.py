#!/usr/bin/env python3
"""Times two shell commands interleaved (A B A B ...) and prints one table row.

    bench/ab.py LABEL PAIRS RFM_COMMAND PEER_COMMAND [NOTE]

Each pair runs rfm's command then the peer's; the ratio of a pair is peer
time / rfm time (above 1: rfm is faster). The row gives the median times and
min/median/max of the per-pair ratios, by wall time and by CPU time (user +
system of the child: steadier on a shared machine). NOTE (e.g. both sides'
maximum error) is printed at the end of the row. A failing command stops the
script with its output."""
import os
import statistics
import subprocess
import sys
import time


def run(command):
    t0 = time.perf_counter()
    proc = subprocess.Popen(command, shell=True, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    out = proc.stdout.read()
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t0
    proc.returncode = os.waitstatus_to_exitcode(status)
    if proc.returncode != 0:
        sys.stderr.write(f"failed ({proc.returncode}): {command}\n{out.decode(errors='replace')}\n")
        sys.exit(1)
    return wall, usage.ru_utime + usage.ru_stime


def spread(values):
    return f"{min(values):.2f}/{statistics.median(values):.2f}/{max(values):.2f}"


def main():
    if len(sys.argv) < 5:
        sys.exit(__doc__)
    label, pairs, ours, peer = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4]
    note = sys.argv[5] if len(sys.argv) > 5 else ""
    run(ours)  # warm the file cache for both sides
    run(peer)
    a, b = [], []
    for _ in range(max(3, pairs)):
        a.append(run(ours))
        b.append(run(peer))
    wall = [pb[0] / pa[0] for pa, pb in zip(a, b)]
    cpu = [pb[1] / max(pa[1], 1e-9) for pa, pb in zip(a, b)]
    print(f"| {label} | {statistics.median(x[0] for x in a):.3f} s | "
          f"{statistics.median(x[0] for x in b):.3f} s | {spread(wall)} | {spread(cpu)} | {note} |",
          flush=True)


if __name__ == "__main__":
    main()
