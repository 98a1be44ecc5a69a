"""rpcfit (PyPI) on the points bench/fit_bench wrote: the rpcfit side of
bench/fit-vs-peers.py. Prints one JSON object: the median CPU time (of the process) of REPEATS
fits (rpcfit's defaults: separate denominators, L-curve regularization), the
time of reading the points (set-up) and the check error.

    python rpcfit_peer.py PREFIX REPEATS
"""
import json
import sys
import time

import numpy as np
from rpcfit import rpc_fit


def load(path):
    a = np.loadtxt(path, delimiter=",", skiprows=1)
    return a[:, 0:3], a[:, 3:5]  # (lon, lat, h), (col, row)


def main(prefix, repeats):
    s0 = time.process_time()
    locs, target = load(prefix + "_control.csv")
    check_locs, check_target = load(prefix + "_check.csv")
    setup = time.process_time() - s0
    times = []
    for _ in range(repeats):
        t0 = time.process_time()
        rpc = rpc_fit.calibrate_rpc(target, locs, separate=True)
        times.append(time.process_time() - t0)
    times.sort()
    col, row = rpc.projection(check_locs[:, 0], check_locs[:, 1], check_locs[:, 2])
    err = np.hstack([np.asarray(col).reshape(-1, 1) - check_target[:, :1],
                     np.asarray(row).reshape(-1, 1) - check_target[:, 1:2]])
    print(json.dumps({"tool": "rpcfit", "variant": "defaults", "control": len(locs),
                      "check": len(check_locs), "time_s": times[len(times) // 2],
                      "setup_s": setup, "check_rms_px": float(np.sqrt(np.mean(err ** 2))),
                      "check_max_px": float(np.max(np.abs(err)))}))


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]))
