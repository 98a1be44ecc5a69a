#!/bin/sh
# rfm's fit against rpcfit (PyPI) on identical terrain-independent points of
# the SPOT-like sample: the default 500-point grid (10 x 10 x 5) and a
# 100,000-point grid (100 x 100 x 10). Not run by CI.
#   bench/fit_vs_rpcfit.sh [BUILD_DIR] [PYTHON]
# PYTHON must have rpcfit: python3 -m venv /tmp/venv-rpcfit &&
#   /tmp/venv-rpcfit/bin/pip install rpcfit
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
python=${2:-/tmp/venv-rpcfit/bin/python}
model=$here/../samples/spot_pushbroom.json
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

for size in "10 5 18 3" "100 10 40 1"; do
  set -- $size
  prefix=$tmp/g$1
  "$build/bench/fit_bench" "$model" 0 3500 "$1" "$2" "$3" "$prefix" > "$prefix.rfm"
  "$python" "$here/fit_vs_rpcfit.py" "$prefix" "$4" > "$prefix.rpcfit"
  "$python" - "$prefix.rfm" "$prefix.rpcfit" <<'PY'
import json, sys
ours = [json.loads(l) for l in open(sys.argv[1])]
peer = json.loads(open(sys.argv[2]).read())
print(f"\n{peer['control']} control / {peer['check']} check points")
print(f"{'tool / variant':44s} {'time s':>10s} {'check RMS px':>13s} {'check max px':>13s}")
for r in ours + [peer]:
    print(f"{r['tool'] + ': ' + r['variant']:44s} {r['time_s']:10.4g} {r['check_rms_px']:13.4g} "
          f"{r['check_max_px']:13.4g}")
for r in ours:
    print(f"ratio rpcfit/rfm ({r['variant']}): time {peer['time_s'] / r['time_s']:.3g}x, "
          f"check RMS {peer['check_rms_px'] / max(r['check_rms_px'], 1e-300):.3g}x")
PY
done
