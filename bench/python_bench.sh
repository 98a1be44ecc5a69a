#!/bin/sh
# rfm's Python module against GDAL's Python transformer and rpcm (PyPI, in a
# venv that sees Debian's numpy and GDAL): bench/python_bench.py. Not run by CI.
#   bench/python_bench.sh [BUILD_DIR] [MODEL] [POINTS] [PAIRS]
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
venv=${RFM_BENCH_VENV:-/tmp/venv-rfm-bench}
if [ ! -x "$venv/bin/python" ]; then
  /usr/bin/python3 -m venv --system-site-packages "$venv"
  "$venv/bin/pip" install -q rpcm
fi
shift $(( $# > 0 ? 1 : 0 ))
OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 PYTHONPATH="$build/python" \
  "$venv/bin/python" "$here/python_bench.py" "$@"
