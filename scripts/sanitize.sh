#!/usr/bin/env bash
# Builds the whole project with AddressSanitizer and UndefinedBehaviorSanitizer
# (-DRFM_SANITIZE=ON) in build-asan/ and runs the test suite there.
#   scripts/sanitize.sh [extra cmake arguments]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${RFM_ASAN_BUILD_DIR:-$root/build-asan}
jobs=${RFM_JOBS:-2}
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRFM_SANITIZE=ON \
  -DRFM_WERROR=ON "$@" >/dev/null
cmake --build "$build" --parallel "$jobs"
# GDAL and PROJ are not instrumented: leaks inside them are not ours, but
# everything else aborts the test that triggers it.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
ctest --test-dir "$build" --output-on-failure --parallel "$jobs" --timeout 900
