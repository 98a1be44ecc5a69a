#!/bin/sh
# One row of bench/run-all.sh: peak RSS of rfm ortho and gdalwarp -rpc
# -to RPC_DEM on a 100,000 x 100,000 virtual DEM (a VRT stretching the
# synthetic DEM of bench/ortho_row.sh over a degree), 1024 x 1024 output.
#   bench/dem_memory_row.sh [BUILD_DIR]
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
n=1024
work=/tmp/rfm_bench_ortho_$n
set -- $("$build/bench/ortho_error_bench" scene "$work" "$n" "$here/../../shared/data/rpc/orthority/qb2_basic1b.tif")
image=$1
shift
grid="$* -r near -overwrite -q"
# 100,000 x 100,000 cells of 1e-5 degree, the scene's DEM stretched into
# the middle (GDAL resamples it on every read).
python3 - "$work" <<'PY'
import re, subprocess, sys
work = sys.argv[1]
info = subprocess.run(["gdalinfo", f"{work}/dem.tif"], capture_output=True, text=True).stdout
w, h = map(int, re.search(r"Size is (\d+), (\d+)", info).group(1, 2))
x, y = map(float, re.search(r"Origin = \(([-0-9.e]+),([-0-9.e]+)\)", info).group(1, 2))
px = float(re.search(r"Pixel Size = \(([-0-9.e]+),", info).group(1))
cell, off = 1e-5, 50000
scale = px / cell
open(f"{work}/huge.vrt", "w").write(f"""<VRTDataset rasterXSize="100000" rasterYSize="100000">
  <SRS>EPSG:4326</SRS>
  <GeoTransform>{x - off * cell:.10f}, {cell}, 0.0, {y + off * cell:.10f}, 0.0, -{cell}</GeoTransform>
  <VRTRasterBand dataType="Float32" band="1">
    <SimpleSource>
      <SourceFilename relativeToVRT="1">dem.tif</SourceFilename>
      <SourceBand>1</SourceBand>
      <SrcRect xOff="0" yOff="0" xSize="{w}" ySize="{h}"/>
      <DstRect xOff="{off}" yOff="{off}" xSize="{w * scale:.6f}" ySize="{h * scale:.6f}"/>
    </SimpleSource>
  </VRTRasterBand>
</VRTDataset>
""")
PY
exec python3 - "$build/converter/rfm ortho $image $work/rh.tif --dem $work/huge.vrt --fallback-height 703 $grid" \
  "gdalwarp -rpc -to RPC_DEM=$work/huge.vrt $grid $image $work/gh.tif" <<'PY'
import os, subprocess, sys, time
def run(cmd):
    t0 = time.perf_counter()
    p = subprocess.Popen(cmd, shell=True)
    _, status, u = os.wait4(p.pid, 0)
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit(f"failed: {cmd}")
    return time.perf_counter() - t0, u.ru_maxrss / 1024
ro, go = run(sys.argv[1]), run(sys.argv[2])
print(f"| DEM memory: ortho 1024² on a 100,000² VRT DEM | {ro[0]:.3f} s | {go[0]:.3f} s | "
      f"one run | one run | peak RSS rfm {ro[1]:.0f} MB, gdalwarp {go[1]:.0f} MB |", flush=True)
PY
