#!/usr/bin/env python3
"""rfm's RFM fit against rpcfit (PyPI) and OTB's RPCSolver (Debian libotb-dev)
on identical terrain-independent points of the SPOT-like sample. Not run by CI.

    bench/fit-vs-peers.py [--build DIR] [--pairs N] [--sizes 500,2k,10k,50k,100k,500k] [--no-otb]

Every tool fits the same control points (order 3, separate denominators, each
tool's defaults otherwise) and is judged on the same check points. The runs
are interleaved (rfm, rpcfit, OTB, rfm, rpcfit, OTB, ...), one process each,
on one thread each (OPENBLAS_NUM_THREADS=1 for rpcfit's numpy). Times are CPU
times of the process (the machine may be shared: wall time would count the
waits for a core). A run's time is the median of its repeated fits; reading the points (set-up) is reported
apart. The ratios are peer time / rfm time of the runs of one pair: min,
median and max over the pairs.

rpcfit goes into a venv this script owns under $XDG_CACHE_HOME/rfm-bench
(~/.cache/rfm-bench); the OTB peer (bench/otb_fit_peer.cpp) is compiled there
when Debian's libotb-dev is installed, else its rows say so.
"""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
MODEL = os.path.join(ROOT, "samples", "spot_pushbroom.json")
CACHE = os.path.join(os.environ.get("XDG_CACHE_HOME", os.path.expanduser("~/.cache")), "rfm-bench")
OTB_INCLUDE = "/usr/include/OTB-8.1"
ITK_INCLUDE = "/usr/include/ITK-4.13"
ONE_THREAD = {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
# points -> (control grid, layers, fit repeats inside one run)
SIZES = {"500": (10, 5, 21), "2k": (20, 5, 11), "10k": (50, 4, 5), "50k": (100, 5, 3),
         "100k": (100, 10, 3), "500k": (100, 50, 1)}
CHECK_GRID = 40
HEIGHTS = ("0", "3500")


def log(msg):
    print(msg, file=sys.stderr, flush=True)


def rpcfit_python():
    venv = os.path.join(CACHE, "venv")
    python = os.path.join(venv, "bin", "python")
    if not os.path.exists(python):
        log(f"creating {venv} (pip install rpcfit)")
        subprocess.run([sys.executable, "-m", "venv", venv], check=True)
        subprocess.run([python, "-m", "pip", "install", "-q", "rpcfit"], check=True)
    return python


def otb_peer():
    if not os.path.exists(os.path.join(OTB_INCLUDE, "otbRPCSolver.h")):
        return None
    src = os.path.join(HERE, "otb_fit_peer.cpp")
    exe = os.path.join(CACHE, "otb_fit_peer")
    header = os.path.join(HERE, "otb_peer_points.hpp")
    if not os.path.exists(exe) or os.path.getmtime(exe) < max(os.path.getmtime(src),
                                                              os.path.getmtime(header)):
        log("compiling the OTB peer")
        os.makedirs(CACHE, exist_ok=True)
        subprocess.run(["g++", "-O2", "-std=c++17", "-I" + OTB_INCLUDE, "-I" + ITK_INCLUDE, src,
                        "-o", exe, "-lOTBProjection-8.1", "-lOTBMetadata-8.1", "-lITKCommon-4.13"],
                       check=True)
    return exe


def run_json(cmd):
    env = dict(os.environ, **ONE_THREAD)
    out = subprocess.run(cmd, check=True, capture_output=True, text=True, env=env).stdout
    return json.loads(out.strip().splitlines()[-1])


def fmt_ratio(values):
    return f"{min(values):.3g} / {statistics.median(values):.3g} / {max(values):.3g}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--pairs", type=int, default=5)
    ap.add_argument("--sizes", default=",".join(SIZES))
    ap.add_argument("--no-otb", action="store_true",
                    help="leave OTB out (its RPCSolver takes minutes at 500k points)")
    args = ap.parse_args()
    fit_bench = os.path.join(args.build, "bench", "fit_bench")
    python = rpcfit_python()
    otb = None if args.no_otb else otb_peer()
    tmp = tempfile.mkdtemp(prefix="rfm-fit-bench-")
    try:
        lscpu = subprocess.run(["lscpu"], capture_output=True, text=True).stdout
        cpu = next((l.split(":", 1)[1].strip() for l in lscpu.splitlines()
                    if l.startswith("Model name")), "?")
        print(f"machine: {cpu}, {os.cpu_count()} cores; every tool on 1 thread; "
              f"{args.pairs} interleaved runs per tool")
        if args.no_otb:
            print("OTB: left out (--no-otb)")
        elif otb is None:
            print("OTB: not installed (apt-get install libotb-dev): no OTB rows")
        for size in args.sizes.split(","):
            grid, layers, repeats = SIZES[size]
            prefix = os.path.join(tmp, size)
            subprocess.run([fit_bench, "points", MODEL, *HEIGHTS, str(grid), str(layers),
                            str(CHECK_GRID), prefix], check=True)
            tools = {
                "rfm auto (GCV, default)": [fit_bench, "fit", prefix, "auto", str(repeats)],
                "rfm none": [fit_bench, "fit", prefix, "none", str(repeats)],
                "rpcfit (defaults)": [python, os.path.join(HERE, "rpcfit_peer.py"), prefix,
                                      str(max(1, repeats // 4))],
            }
            if otb:
                tools["OTB RPCSolver"] = [otb, prefix, str(repeats)]
            runs = {name: [] for name in tools}
            for p in range(args.pairs):
                for name, cmd in tools.items():
                    runs[name].append(run_json(cmd))
                log(f"{size}: pair {p + 1}/{args.pairs} done")
            first = next(iter(runs.values()))[0]
            print(f"\n{first['control']} control / {first['check']} check points "
                  f"({grid} x {grid} x {layers} grid)")
            print(f"{'tool':26s} {'fit CPU s':>14s} {'set-up s':>9s} "
                  f"{'check RMS px':>13s} {'check max px':>13s}")
            for name, rs in runs.items():
                t = statistics.median(r["time_s"] for r in rs)
                s = statistics.median(r["setup_s"] for r in rs)
                print(f"{name:26s} {t:14.4g} {s:9.3g} {rs[0]['check_rms_px']:13.3g} "
                      f"{rs[0]['check_max_px']:13.3g}")
            for ours in ("rfm auto (GCV, default)", "rfm none"):
                for peer in tools:
                    if peer.startswith("rfm"):
                        continue
                    ratios = [b["time_s"] / a["time_s"] for a, b in zip(runs[ours], runs[peer])]
                    print(f"ratio {peer} / {ours}: time min/median/max {fmt_ratio(ratios)}")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
