#!/bin/sh
# Every ratio of bench/ in one table (not run by CI; takes a while).
#   bench/run-all.sh [BUILD_DIR] [PAIRS]
# Each row is one script that prints one table line: rfm against its peer,
# interleaved (A B A B ..., at least 3 pairs, bench/ab.py), the same thread
# count on both sides (one), ratio = peer time / rfm time as min/median/max
# over the pairs, and each side's accuracy. Builds bench/ if needed; puts
# rpcfit into the venv bench/fit-vs-peers.py owns ($XDG_CACHE_HOME/rfm-bench/venv,
# ~/.cache/rfm-bench/venv) and uses OTB when
# Debian's otb packages are installed.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
pairs=${2:-3}
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 GDAL_NUM_THREADS=1
cmake --build "$build" --target rfm ortho_error_bench transform_bench fit_bench >/dev/null

venv=${XDG_CACHE_HOME:-$HOME/.cache}/rfm-bench/venv
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv" && "$venv/bin/pip" install -q rpcfit || echo "(rpcfit not installable)"
fi
if command -v otbcli_ReadImageInfo >/dev/null 2>&1; then otb=yes; else otb="no (not installed)"; fi

echo "Machine: $(nproc --all) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'),"\
  "$(gdal-config --version 2>/dev/null | sed 's/^/GDAL /'), load $(cut -d' ' -f1-3 /proc/loadavg); OTB: $otb"
echo "uptime: $(uptime)"
echo "| row | rfm (median) | peer (median) | ratio wall min/med/max | ratio CPU min/med/max | accuracy |"
echo "|---|---|---|---|---|---|"
"$here/ortho_row.sh" dem 1024 "$build" "$pairs"
"$here/ortho_row.sh" dem 4096 "$build" "$pairs"
"$here/ortho_row.sh" floor 4096 "$build" "$pairs"
"$here/ortho_row.sh" dem 8192 "$build" "$pairs"
"$here/ortho_row.sh" floor 8192 "$build" "$pairs"
"$here/ortho_row.sh" bilinear 4096 "$build" "$pairs"
"$here/ortho_row.sh" exact 1024 "$build" "$pairs"
"$here/ortho_row.sh" exact 4096 "$build" "$pairs"
"$here/ortho_row.sh" height 4096 "$build" "$pairs"
"$here/inverse_row.sh" 1000 "$build" "$pairs"
"$here/inverse_row.sh" 1000000 "$build" "$pairs"
"$here/inverse_kernel_row.sh" "$build" "$pairs"
"$here/dem_memory_row.sh" "$build"
"$build/bench/image_correction_bench" "$here/../../shared/data/rpc/shareloc/wv3_20.NTF" 1000000 scanlines | sed -n 's/^ground -> image \(.*\)$/| ground -> image with image correction: \1 |/p'
# Fit rows: rfm vs rpcfit and OTB (its own tables; OTB when libotb-dev is installed).
"$here/fit-vs-peers.py" --build "$build" --pairs "$pairs"
# The Python module against GDAL's Python transformer and rpcm (several lines).
"$here/python_bench.sh" "$build"
# GCP fits with defaults against rpcfit on the same simulated GCP sets (accuracy only).
"$here/gcp_accuracy.sh" "$build" "$venv/bin/python"
