#!/usr/bin/env bash
# The test command: installs dependencies, builds, runs the whole suite.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/install-deps.sh"
bash "$root/scripts/build.sh"
build=${RFM_BUILD_DIR:-$root/build}
ctest --test-dir "$build" --output-on-failure --parallel "$(nproc)" --timeout 900
# A 20-second smoke of every fuzz target (clang, ASan/UBSan; its own build in
# build-fuzz/, about 10 minutes on 2 cores): a reader that crashes on the
# seeds or near them fails the test command. RFM_FUZZ_SMOKE=0 skips it.
if [ "${RFM_FUZZ_SMOKE:-1}" != 0 ]; then
  bash "$root/scripts/fuzz.sh" 20
fi
