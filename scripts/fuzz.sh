#!/usr/bin/env bash
# Builds the libFuzzer targets with clang in build-fuzz/ and runs each for
# SECONDS (default 60), seeded from ../shared/data (copied into a temporary
# folder, never into the repository) and tests/fuzz/seeds. Exits non-zero when
# any target finds a crash, hang, leak or sanitizer report; the reproducer is
# kept in build-fuzz/artifacts/.
#   scripts/fuzz.sh [SECONDS]
set -euo pipefail
seconds=${1:-60}
root=$(cd "$(dirname "$0")/.." && pwd)
build=${RFM_FUZZ_BUILD_DIR:-$root/build-fuzz}
data=$root/../shared/data
jobs=${RFM_JOBS:-2}

CC=clang CXX=clang++ cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DRFM_BUILD_FUZZERS=ON -DRFM_BUILD_TESTS=OFF -DRFM_BUILD_PLUGIN=OFF -DRFM_BUILD_BENCH=OFF \
  -DRFM_WERROR=ON >/dev/null
targets=(fuzz_rpb fuzz_rpc_txt fuzz_alos_rpc fuzz_json_model)
cmake --build "$build" --parallel "$jobs" --target "${targets[@]}"

work=$(mktemp -d "${TMPDIR:-/tmp}/rfm-fuzz.XXXXXX")
trap 'rm -rf "$work"' EXIT
seed() {  # seed TARGET FILE...
  mkdir -p "$work/$1"
  local target=$1
  shift
  for f in "$@"; do [ -f "$f" ] && cp "$f" "$work/$target/"; done
  return 0
}
seed fuzz_rpb "$data"/rpc/gdal_autotest/*.RPB
seed fuzz_rpc_txt "$data"/rpc/gdal_autotest/*_rpc.txt "$data"/rpc/gdal_autotest/test_rpc.txt \
  "$data"/rpc/gdal_autotest/*.rpc "$data"/rpc/rpcm/*.txt "$data"/rpc/rpcm/*_RPC.TXT
seed fuzz_alos_rpc "$data"/rpc/gdal_autotest/RPC-*.txt
seed fuzz_json_model "$root"/tests/fuzz/seeds/json_model/*.json "$data"/rpc/rpcm/*.json

mkdir -p "$build/artifacts"
declare -A dicts=([fuzz_rpb]=rpb.dict [fuzz_rpc_txt]=rpc_txt.dict [fuzz_json_model]=json_model.dict)
status=0
for t in "${targets[@]}"; do
  echo "== $t: $(ls "$work/$t" | wc -l) seeds, ${seconds} s"
  dict=()
  [ -n "${dicts[$t]:-}" ] && dict=(-dict="$root/tests/fuzz/${dicts[$t]}")
  if ! "$build/tests/fuzz/$t" "$work/$t" "${dict[@]}" -max_total_time="$seconds" -timeout=10 \
      -rss_limit_mb=2048 -max_len=16384 -print_final_stats=1 \
      -artifact_prefix="$build/artifacts/$t-" >"$work/$t.log" 2>&1; then
    status=1
    echo "!! $t FAILED; reproducer under $build/artifacts/"
    tail -n 60 "$work/$t.log"
  fi
  # The last status line (executions, coverage, features) and final stats.
  grep -E '^#[0-9]+.*(DONE|pulse|NEW|REDUCE)' "$work/$t.log" | tail -n 1 || true
  grep -E '^stat::(number_of_executed_units|average_exec_per_sec|peak_rss_mb)' "$work/$t.log" || true
done
exit $status
