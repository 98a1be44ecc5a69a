#!/bin/sh
# rfm's GCP fit with its defaults against rpcfit (PyPI, its defaults) and OTB
# 8.1's RPCSolver (Debian libotb-dev, its defaults) on the same simulated GCP
# sets (bench/gcp_accuracy_bench.cpp): check RMS and max over the image and
# height range. Accuracy only, no timings. Not run by CI.
#   bench/gcp_accuracy.sh [BUILD_DIR] [PYTHON]
# PYTHON must have rpcfit; by default the venv bench/fit-vs-peers.py and
# bench/run-all.sh make (~/.cache/rfm-bench/venv)
# The OTB peer (bench/otb_gcp_peer.cpp) is compiled here when OTB's headers
# are installed (apt-get install libotb-dev), else its columns are '-'.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
python=${2:-${XDG_CACHE_HOME:-$HOME/.cache}/rfm-bench/venv/bin/python}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
"$build/bench/gcp_accuracy_bench" "$here/../samples" "$tmp/g" > "$tmp/rfm.jsonl"
cases=$(python3 -c 'import json,sys; print(" ".join(json.loads(l)["case"] for l in open(sys.argv[1])))' "$tmp/rfm.jsonl")
"$python" "$here/gcp_accuracy_rpcfit.py" "$tmp/g" $cases > "$tmp/rpcfit.jsonl"
# OTB: the include dirs and libraries of bench/fit-vs-peers.py, plus
# OTBCommon for the logger the peer sends to stderr.
otb_include=/usr/include/OTB-8.1 itk_include=/usr/include/ITK-4.13
: > "$tmp/otb.jsonl"
if { pkg-config --exists otb 2>/dev/null || [ -f "$otb_include/otbRPCSolver.h" ]; } &&
   [ -d "$itk_include" ]; then
  g++ -O2 -std=c++17 -I"$otb_include" -I"$itk_include" "$here/otb_gcp_peer.cpp" \
    -o "$tmp/otb_gcp_peer" -lOTBProjection-8.1 -lOTBMetadata-8.1 -lOTBCommon-8.1 \
    -lITKCommon-4.13
  "$tmp/otb_gcp_peer" "$tmp/g" $cases > "$tmp/otb.jsonl"
else
  echo "OTB: not installed (apt-get install libotb-dev): OTB columns '-'"
fi
python3 - "$tmp/rfm.jsonl" "$tmp/rpcfit.jsonl" "$tmp/otb.jsonl" <<'PY'
import json, sys
ours = [json.loads(l) for l in open(sys.argv[1])]
peer = {r["case"]: r for r in map(json.loads, open(sys.argv[2]))}
otb = {r["case"]: r for r in map(json.loads, open(sys.argv[3]))}
def f(v):
    return f"{v:.3f}" if isinstance(v, (int, float)) and v == v else "-"
print(f"{'case':26s} {'rfm variant':18s} {'rfm RMS':>9s} {'rfm max':>9s} {'found':>7s} "
      f"{'rpcfit RMS':>11s} {'rpcfit max':>11s} {'OTB RMS':>10s} {'OTB max':>11s}")
for r in ours:
    p = peer.get(r["case"], {})
    o = otb.get(r["case"], {})
    found = f"{r['found']}/{r['blunders']}" + (f"+{r['good_removed']}" if r["good_removed"] else "")
    variant = r["variant"] if r["result"] == "fitted" else r["result"][:18]
    print(f"{r['case']:26s} {variant:18s} {f(r['check_rms_px']):>9s} {f(r['check_max_px']):>9s} "
          f"{found:>7s} {f(p.get('check_rms_px')):>11s} {f(p.get('check_max_px')):>11s} "
          f"{f(o.get('check_rms_px')):>10s} {f(o.get('check_max_px')):>11s}")
for r in ours:
    if r["result"] != "fitted":
        print(f"{r['case']}: rfm {r['result']}")
    if peer.get(r["case"], {}).get("result", "fitted") != "fitted":
        print(f"{r['case']}: rpcfit {peer[r['case']]['result']}")
    if otb.get(r["case"], {}).get("result", "fitted") != "fitted":
        print(f"{r['case']}: OTB {otb[r['case']]['result']}")
PY
