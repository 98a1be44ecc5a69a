#!/usr/bin/env bash
# Whether a warped VRT resamples as the GeoTIFF of the same `rfm ortho`: the
# ODM image 100_0005_0142 (strong lens) through its lens-corrected model, a
# texture image, bilinear and cubic, at the default pixel size and 4x coarser
# (the warp kernel widened). Prints, per case, the share of pixels where the
# VRT (read by gdal_translate) differs from the GeoTIFF, and each output's
# distance from the 1:1-kernel bilinear resampling of the positions the
# model gives (a coordinate image warped with XSCALE=YSCALE=1).
#   bash bench/ortho_kernel_scale.sh [BUILD_DIR]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
rfm=$build/converter/rfm
export GDAL_DRIVER_PATH=$build/gdalplugins
odm=$here/../shared/data/rigorous/orthority_frame/reconstruction.json
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
# Cameras 186.5 m above the topocentric origin (altitude 0): 100 to 150 m below.
"$rfm" fit -q --model "$odm" --height-range 36.5 86.5 -o '{name}.json' 2>/dev/null
model=100_0005_0142.json
/usr/bin/python3 - <<'PY'
from osgeo import gdal
import numpy as np
w, h = 1368, 912
c, r = np.meshgrid(np.arange(w), np.arange(h))
v = (124 + 123 * np.sin(c / 17.0) * np.cos(r / 11.0)).astype(np.uint8)
ds = gdal.GetDriverByName('GTiff').Create('texture.tif', w, h, 1, gdal.GDT_Byte)
ds.GetRasterBand(1).WriteArray(v)
ds = gdal.GetDriverByName('GTiff').Create('coords.tif', w, h, 2, gdal.GDT_Float64)
ds.GetRasterBand(1).WriteArray(c + 0.5)
ds.GetRasterBand(2).WriteArray(r + 0.5)
ds = None
PY
cat > compare.py <<'PY'
import sys
from osgeo import gdal
import numpy as np
label, tif, vrt_tif, coords = sys.argv[1:5]
tex = gdal.Open('texture.tif').ReadAsArray().astype(float)
e = gdal.Open(coords).ReadAsArray()
col, row = e[0], e[1]
valid = (col >= 2) & (row >= 2) & (col <= tex.shape[1] - 2) & (row <= tex.shape[0] - 2)
x = np.where(valid, col - 0.5, 0)
y = np.where(valid, row - 0.5, 0)
x0, y0 = np.floor(x).astype(int), np.floor(y).astype(int)
fx, fy = x - x0, y - y0
x1, y1 = np.minimum(x0 + 1, tex.shape[1] - 1), np.minimum(y0 + 1, tex.shape[0] - 1)
ref = (tex[y0, x0] * (1 - fx) * (1 - fy) + tex[y0, x1] * fx * (1 - fy) +
       tex[y1, x0] * (1 - fx) * fy + tex[y1, x1] * fx * fy)
a = gdal.Open(tif).ReadAsArray().astype(float)
b = gdal.Open(vrt_tif).ReadAsArray().astype(float)
d = np.abs(a - b)[valid]
da, db = np.abs(a - ref)[valid], np.abs(b - ref)[valid]
print(f"{label:28s} {valid.sum():8d} px  VRT != GeoTIFF {100 * (d > 0).mean():6.2f}% (max {d.max():.0f} DN)"
      f"  >1 DN from 1:1 kernel: GeoTIFF {100 * (da > 1).mean():5.2f}%  VRT {100 * (db > 1).mean():5.2f}%")
PY
for tr in "" "-tr 0.0000063 0.0000063"; do
  "$rfm" ortho coords.tif coords_o.tif --model $model --height 61.5 -r bilinear -q $tr \
    -wo XSCALE=1 -wo YSCALE=1 --overwrite
  for r in bilinear cubic; do
    "$rfm" ortho texture.tif o.tif --model $model --height 61.5 -r $r -q $tr --overwrite
    "$rfm" ortho texture.tif o.vrt --model $model --height 61.5 -r $r -q -of VRT $tr --overwrite
    gdal_translate -q o.vrt v.tif
    /usr/bin/python3 compare.py "$r ${tr:-(default pixel size)}" o.tif v.tif coords_o.tif
  done
done
echo "load: $(uptime | sed 's/.*load average: //')"
