#!/usr/bin/env bash
# ThreadSanitizer over the multi-threaded paths of the transformer, the
# plugin and rfm ortho: builds the CLI and the plugin with -DRFM_TSAN=ON in
# build-tsan/ and runs the GDAL tools directly (not through the test
# harness, whose popen() TSAN's fork interception does not survive), each on
# the ortho sample with 2 or 4 warp threads: rfm ortho -multi, the warped VRT
# read by gdal_translate and gdalwarp -multi, and its overview, and rfm ortho
# -multi on a DEM large enough to be read by tiles. The GDAL tools load the
# instrumented plugin with the TSAN runtime preloaded. Exits non-zero on any
# TSAN report; reports inside GDAL itself are suppressed (tests/tsan.supp).
# Not part of CI: a separate build of the library, the CLI and the plugin
# (about 100 files: 30 min on the shared 2-core machine, minutes when ccache
# has them), then about a minute of runs. Extra arguments go to cmake.
#   scripts/tsan.sh [CMAKE_ARGS...]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${RFM_TSAN_BUILD_DIR:-$root/build-tsan}
jobs=${RFM_JOBS:-2}
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRFM_TSAN=ON \
  -DRFM_BUILD_TESTS=OFF -DRFM_BUILD_BENCH=OFF -DRFM_WERROR=ON "$@" >/dev/null
cmake --build "$build" --parallel "$jobs" --target rfm gdal_RFM
work=$(mktemp -d "${TMPDIR:-/tmp}/rfm-tsan.XXXXXX")
trap 'rm -rf "$work"' EXIT
s=$root/samples/ortho
grid="-te 6.9925 44.9965 7.0075 45.0035 -tr 0.00002 0.00002"
common="--model $s/ortho_affine.json --dem $s/ortho_dem.tif $grid -q"
export GDAL_DRIVER_PATH=$build/gdalplugins
# Reports inside GDAL itself are not findings (tests/tsan.supp).
export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:exitcode=66:second_deadlock_stack=1:suppressions=$root/tests/tsan.supp}
runtime=$(gcc -print-file-name=libtsan.so)
status=0
step() {  # step NAME COMMAND...
  local name=$1
  shift
  if "$@" >"$work/$name.log" 2>&1; then
    echo "ok   $name"
  else
    status=1
    echo "FAIL $name"
    tail -n 40 "$work/$name.log"
  fi
}
step ortho-multi "$build/converter/rfm" ortho "$s/ortho_image.tif" "$work/m.tif" $common \
  -multi -wo NUM_THREADS=4
step ortho-terrain-multi "$build/converter/rfm" ortho "$s/ortho_image.tif" "$work/t.tif" \
  --dem "$s/ortho_dem.tif" $grid -q --terrain-approx -multi -wo NUM_THREADS=4
# The same DEM as a 11200 x 8400 VRT (376 MB as float): read by tiles through
# the shared tile cache, which the warp threads fill concurrently.
cat >"$work/tiled_dem.vrt" <<EOF
<VRTDataset rasterXSize="11200" rasterYSize="8400">
  <SRS>EPSG:4326</SRS>
  <GeoTransform>6.986, 0.0000025, 0, 45.0075, 0, -0.0000018</GeoTransform>
  <VRTRasterBand dataType="Float32" band="1">
    <SimpleSource>
      <SourceFilename relativeToVRT="0">$s/ortho_dem.tif</SourceFilename>
      <SourceBand>1</SourceBand>
      <SrcRect xOff="0" yOff="0" xSize="112" ySize="84"/>
      <DstRect xOff="0" yOff="0" xSize="11200" ySize="8400"/>
    </SimpleSource>
  </VRTRasterBand>
</VRTDataset>
EOF
step ortho-tiled-dem-multi "$build/converter/rfm" ortho "$s/ortho_image.tif" "$work/d.tif" \
  --model "$s/ortho_affine.json" --dem "$work/tiled_dem.vrt" $grid -q -multi -wo NUM_THREADS=4
step ortho-vrt "$build/converter/rfm" ortho "$s/ortho_image.tif" "$work/a.vrt" $common -of VRT \
  -wo NUM_THREADS=4
step vrt-translate env LD_PRELOAD="$runtime" gdal_translate -q "$work/a.vrt" "$work/v.tif"
step vrt-gdalwarp-multi env LD_PRELOAD="$runtime" gdalwarp -q -multi -wo NUM_THREADS=4 $grid \
  "$work/a.vrt" "$work/w.tif"
step vrt-overview env LD_PRELOAD="$runtime" gdal_translate -q -outsize 50% 50% "$work/a.vrt" \
  "$work/o.tif"
exit $status
