#!/bin/sh
# Every ratio of bench/ in one run (not run by CI; takes a while).
#   bench/run-all.sh [BUILD_DIR] [PAIRS]
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
pairs=${2:-5}
cmake --build "$build" --target fit_bench >/dev/null
"$here/fit-vs-peers.py" --build "$build" --pairs "$pairs"
