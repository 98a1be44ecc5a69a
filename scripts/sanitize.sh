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
# Pass 1, every test: the GDAL tools the tests run (gdaltransform, gdalwarp,
# gdal_translate, python3 for QGIS) load the instrumented plugin through
# GDAL_DRIVER_PATH, so the sanitizer runtimes are preloaded into them; their
# own leaks at exit are GDAL's, so leak detection is off in this pass.
runtime="$(gcc -print-file-name=libasan.so):$(gcc -print-file-name=libubsan.so)"
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
LD_PRELOAD=$runtime ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:strict_string_checks=1 \
  ctest --test-dir "$build" --output-on-failure --parallel "$jobs" --timeout 900
# Pass 2, the tests that stay in-process (no GDAL tool loads the plugin):
# with leak detection. GDAL and PROJ are not instrumented; leaks inside them
# would still be reported, so none is suppressed.
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1 \
  ctest --test-dir "$build" --output-on-failure --parallel "$jobs" --timeout 900 \
  -E '^(AttachModel|Cli|CliFit|FitCommand|GcpCommands|GcpIo|Ortho|Plugin)\.|InstallPackage'
