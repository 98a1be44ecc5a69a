#!/usr/bin/env bash
# Configures and builds rfm in build/ (or $RFM_BUILD_DIR).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${RFM_BUILD_DIR:-$root/build}
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRFM_WERROR=ON "$@" >/dev/null
cmake --build "$build" --parallel "$(nproc)"
