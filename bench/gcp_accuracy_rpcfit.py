"""rpcfit (PyPI) on the GCP sets that gcp_accuracy_bench wrote, with its
defaults (calibrate_rpc, separate denominators): check RMS (per axis) and max
(Euclidean) px against the exact check points. One JSON object per line."""
import json
import sys

import numpy as np
from rpcfit import rpc_fit


def load(path):
    a = np.loadtxt(path, delimiter=",", skiprows=1)
    return a[:, 0:3], a[:, 3:5]  # (lon, lat, h), (col, row)


def main(prefix, cases):
    for case in cases:
        locs, target = load(f"{prefix}_{case}_control.csv")
        check_locs, check_target = load(f"{prefix}_{case}_check.csv")
        try:
            rpc = rpc_fit.calibrate_rpc(target, locs, separate=True)
            col, row = rpc.projection(check_locs[:, 0], check_locs[:, 1], check_locs[:, 2])
            d = np.hstack([np.asarray(col).reshape(-1, 1) - check_target[:, :1],
                           np.asarray(row).reshape(-1, 1) - check_target[:, 1:2]])
            rms, worst, result = float(np.sqrt(np.mean(d ** 2))), float(
                np.max(np.hypot(d[:, 0], d[:, 1]))), "fitted"
        except Exception as e:  # a peer failure is a row, not the end of the table
            rms, worst, result = float("nan"), float("nan"), f"failed: {e}"[:60]
        nan_to_none = lambda v: v if v == v else None
        print(json.dumps({"case": case, "tool": "rpcfit", "check_rms_px": nan_to_none(rms),
                          "check_max_px": nan_to_none(worst), "result": result}))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2:])
