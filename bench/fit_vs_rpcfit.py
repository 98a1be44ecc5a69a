"""rpcfit (PyPI) on the points that fit_bench wrote: fit time and check
accuracy, one JSON object per line (the peer of bench/fit_bench.cpp)."""
import json
import sys
import time

import numpy as np
from rpcfit import rpc_fit


def load(path):
    a = np.loadtxt(path, delimiter=",", skiprows=1)
    return a[:, 0:3], a[:, 3:5]  # (lon, lat, h), (col, row)


def main(prefix, repeats):
    locs, target = load(prefix + "_control.csv")
    check_locs, check_target = load(prefix + "_check.csv")
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        rpc = rpc_fit.calibrate_rpc(target, locs, separate=True)
        best = min(best, time.perf_counter() - t0)
    col, row = rpc.projection(check_locs[:, 0], check_locs[:, 1], check_locs[:, 2])
    err = np.hstack([np.asarray(col).reshape(-1, 1) - check_target[:, :1],
                     np.asarray(row).reshape(-1, 1) - check_target[:, 1:2]])
    print(json.dumps({"tool": "rpcfit", "variant": "separate, L-curve (defaults)",
                      "control": len(locs), "check": len(check_locs), "time_s": best,
                      "check_rms_px": float(np.sqrt(np.mean(err ** 2))),
                      "check_max_px": float(np.max(np.abs(err)))}))


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]) if len(sys.argv) > 2 else 1)
