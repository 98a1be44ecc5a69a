#!/usr/bin/env bash
# Builds the libFuzzer targets with clang in build-fuzz/ and runs each for
# SECONDS (default 60), one after the other, seeded from ../shared/data
# (copied into a temporary folder, never into the repository) and
# tests/fuzz/seeds. Exits non-zero when any target finds a crash, hang, leak
# or sanitizer report; the reproducer is kept in build-fuzz/artifacts/.
# RFM_FUZZ_TARGETS="fuzz_gcps fuzz_dimap" runs only those; RFM_FUZZ_NICE=10
# runs them under nice (a shared machine); RFM_FUZZ_LOG_DIR=/tmp/fuzz-logs
# keeps each target's libFuzzer log there (default: deleted with the
# temporary seed folder).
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
all_targets=(fuzz_rpb fuzz_rpc_txt fuzz_alos_rpc fuzz_json_model fuzz_dimap fuzz_dg_xml
             fuzz_rigorous_json fuzz_gcps fuzz_vrt_transformer)
read -r -a targets <<<"${RFM_FUZZ_TARGETS:-${all_targets[*]}}"
nice_cmd=()
[ -n "${RFM_FUZZ_NICE:-}" ] && nice_cmd=(nice -n "$RFM_FUZZ_NICE")
cmake --build "$build" --parallel "$jobs" --target "${targets[@]}"

work=$(mktemp -d "${TMPDIR:-/tmp}/rfm-fuzz.XXXXXX")
trap 'rm -rf "$work"' EXIT
logs=${RFM_FUZZ_LOG_DIR:-$work}
mkdir -p "$logs"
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
seed fuzz_dimap "$data"/rpc/shareloc/*.XML "$data"/rpc/gdal_autotest/RPC_md_*.XML \
  "$data"/rpc/gdal_autotest/DIM_md_*.XML "$data"/rpc/rpcm/rpc_SPOT6.xml \
  "$data"/rpc/rpcm/rpc_PLEIADES.xml "$data"/rigorous/shareloc_pleiades/*.XML \
  "$data"/rigorous/cosicorr_noncommercial/*.XML
seed fuzz_dg_xml "$data"/rpc/rpcm/rpc_WV2.xml "$data"/rigorous/rpcm_worldview/*.xml \
  "$data"/rpc/gdal_autotest/md_dg_2.XML
seed fuzz_rigorous_json "$root"/samples/*.json
seed fuzz_vrt_transformer "$root"/tests/fuzz/seeds/vrt_transformer/*.xml
# fuzz_gcps: the first byte picks the format (0 CSV, 1 .points, 2 GeoJSON).
seed_format() {  # seed_format TARGET BYTE FILE...
  mkdir -p "$work/$1"
  local target=$1 byte=$2
  shift 2
  for f in "$@"; do
    [ -f "$f" ] && { printf "\\$(printf %o "$byte")"; cat "$f"; } >"$work/$target/$byte-$(basename "$f")"
  done
  return 0
}
seed_format fuzz_gcps 0 "$data"/rigorous/orthority_frame/*.csv
seed_format fuzz_gcps 2 "$data"/rpc/orthority/gcps.geojson
printf '\001#CRS: GEOGCS["WGS 84"]\nmapX,mapY,pixelX,pixelY,enable\n7.0,45.0,10.5,-20.5,1\n' \
  >"$work/fuzz_gcps/1-points"

mkdir -p "$build/artifacts"
declare -A dicts=([fuzz_rpb]=rpb.dict [fuzz_rpc_txt]=rpc_txt.dict [fuzz_json_model]=json_model.dict
                  [fuzz_rigorous_json]=json_model.dict)
# Metadata XML files are larger than model files.
declare -A max_len=([fuzz_dimap]=131072 [fuzz_dg_xml]=131072)
# 60 s an input before a hang is reported: a model may name any CRS, and
# PROJ's search for it (a CRS name is looked up in its whole database) or for
# its operations from EPSG:4979 takes seconds under the slow unwinder below
# (a VRT's EPSG:9055: 4.6 s of CPU, 0.06 s without sanitizers), which is no
# hang.
per_input_timeout=60
# Leaks inside GDAL itself (tests/fuzz/lsan.supp) are not findings. The
# suppressions match GDAL's function names, which only the slow unwinder sees:
# libgdal has no frame pointers, so the fast one stops at CPLMalloc.
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$root/tests/fuzz/lsan.supp}
export ASAN_OPTIONS=${ASAN_OPTIONS:-fast_unwind_on_malloc=0}
status=0
for t in "${targets[@]}"; do
  echo "== $t: $(ls "$work/$t" | wc -l) seeds, ${seconds} s"
  dict=()
  [ -n "${dicts[$t]:-}" ] && dict=(-dict="$root/tests/fuzz/${dicts[$t]}")
  # From the root: seeds name committed samples by relative paths.
  if ! (cd "$root" && "${nice_cmd[@]}" "$build/tests/fuzz/$t" "$work/$t" "${dict[@]}" -max_total_time="$seconds" -timeout=$per_input_timeout \
      -rss_limit_mb=2048 -max_len="${max_len[$t]:-16384}" -print_final_stats=1 \
      -artifact_prefix="$build/artifacts/$t-" >"$logs/$t.log" 2>&1); then
    status=1
    echo "!! $t FAILED; reproducer under $build/artifacts/"
    tail -n 60 "$logs/$t.log"
  fi
  # The last status line (executions, coverage, features) and final stats.
  grep -E '^#[0-9]+.*(DONE|pulse|NEW|REDUCE)' "$logs/$t.log" | tail -n 1 || true
  grep -E '^stat::(number_of_executed_units|average_exec_per_sec|peak_rss_mb)' "$logs/$t.log" || true
done
exit $status
