#!/usr/bin/env bash
# The main job on the bundled samples: installs what is needed, builds, then
#   1. fits an RFM to each rigorous sample model (Gong & Zhang's
#      terrain-independent scheme) and prints the accuracy tables,
#   2. describes each fitted model (rfm info) and converts it between formats,
#   3. attaches it to an image of the sensor's size and checks that GDAL's own
#      RPC transformer (gdaltransform -rpc) reproduces rfm's evaluation.
#   4. on the orthorectification sample (samples/ortho): simulates GCPs from
#      the true (affine-corrected) geometry, refines the image's RPC with them
#      (rfm refine) and fits a new RPC from them (rfm fit --gcps), then
#      orthorectifies with gdalwarp -rpc and with rfm ortho and writes PNG
#      quick-looks.
# Everything goes to out/ (or $RFM_OUT); nothing in samples/ is changed.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/install-deps.sh"
bash "$root/scripts/build.sh"
build=${RFM_BUILD_DIR:-$root/build}
rfm="$build/converter/rfm"
out=${RFM_OUT:-$root/out}
mkdir -p "$out"
samples="$root/samples"

declare -A dem=([aerial_frame]=aerial_dem.tif [aerial_distorted]=aerial_dem.tif
                [aerial_dlt]=aerial_dem.tif [spot_pushbroom]=spot_dem.tif)

for name in aerial_frame aerial_distorted aerial_dlt spot_pushbroom; do
  echo "=== $name: fit (terrain-independent, check points at DEM heights)"
  "$rfm" fit --model "$samples/$name.json" --dem "$samples/${dem[$name]}" \
    -o "$out/$name.RPB" -o "$out/$name.json" --all-variants \
    --report "$out/${name}_report.json" --quiet --overwrite

  echo "=== $name: rfm info"
  "$rfm" info "$out/$name.RPB"

  echo "=== $name: convert to _RPC.TXT and attach to an image of the sensor's size"
  "$rfm" convert "$out/$name.RPB" "$out/${name}_RPC.TXT" --overwrite
  read -r width height < <(python3 -c "import json,sys; m=json.load(open(sys.argv[1])); \
print(m['image']['width'], m['image']['height'])" "$samples/$name.json")
  image="$out/img_$name.tif"
  rm -f "$image" "${image%.tif}.RPB"
  gdal_create -q -of GTiff -ot Byte -outsize "$width" "$height" -bands 1 \
    -co COMPRESS=DEFLATE -co SPARSE_OK=TRUE "$image"
  "$rfm" convert "$out/$name.RPB" --attach "$image" --overwrite

  echo "=== $name: image centre -> ground on the DEM (rfm) -> image (rfm and GDAL's RPC transformer)"
  centre="$((width / 2)) $((height / 2))"
  ground=$(echo "$centre" | "$rfm" eval --inverse --dem "$samples/${dem[$name]}" "$out/$name.RPB")
  echo "  image centre:                $centre"
  echo "  ground (rfm eval --inverse): $ground"
  echo "  back by rfm eval:            $(echo "$ground" | "$rfm" eval "$out/$name.RPB")"
  echo "  back by gdaltransform -rpc:  $(echo "$ground" | gdaltransform -rpc -i "$image")"
done
echo
echo "=== ortho sample: GCPs from the true geometry (samples/ortho/ortho_affine.json) on the DEM"
o="$root/samples/ortho"
gcps="$out/ortho_gcps.csv"
{
  echo "id,col,row,lon,lat,h"
  for r in 20 100 180 260 340 380; do
    for c in 20 130 240 350 460 580; do
      ground=$(echo "$c $r" | "$rfm" eval --inverse --dem "$o/ortho_dem.tif" "$o/ortho_affine.json")
      read -r lon lat h <<< "$ground"
      echo "g${r}_${c},$c,$r,$lon,$lat,$h"
    done
  done
} > "$gcps"
echo "  $(($(wc -l < "$gcps") - 1)) GCPs in $gcps"

echo "=== ortho sample: rfm refine (affine) of the image's RPC with the GCPs"
"$rfm" refine "$o/ortho_image.RPB" --gcps "$gcps" --correction affine \
  -o "$out/ortho_refined.json" -o "$out/ortho_refined.RPB" --overwrite

echo "=== ortho sample: rfm fit --gcps (variant by cross-validation)"
"$rfm" fit --gcps "$gcps" --order auto --denominator auto -o "$out/ortho_gcpfit.RPB" \
  --overwrite | sed -n '/^Chosen\|^Candidates\|chosen by/p;/^wrote/p'

echo "=== ortho sample: orthorectification (gdalwarp -rpc and rfm ortho) and quick-looks"
export GDAL_DRIVER_PATH="$build/gdalplugins"
grid=(-te 6.9925 44.9965 7.0075 45.0035 -tr 0.00002 0.00002)
for variant in refined gcpfit; do
  img="$out/ortho_image_$variant.tif"
  cp "$o/ortho_image.tif" "$img"
  rm -f "${img%.tif}.RPB"
  "$rfm" convert "$out/ortho_$variant.RPB" --attach "$img" --overwrite > /dev/null
  gdalwarp -q -overwrite -rpc -to "RPC_DEM=$o/ortho_dem.tif" "${grid[@]}" -r near "$img" \
    "$out/gdalwarp_$variant.tif"
done
"$rfm" ortho "$o/ortho_image.tif" "$out/rfm_ortho_refined.tif" --model "$out/ortho_refined.json" \
  --dem "$o/ortho_dem.tif" "${grid[@]}" -r near -overwrite -q
# The reference maps every pixel exactly (-et 0); the other outputs keep their defaults.
"$rfm" ortho "$o/ortho_image.tif" "$out/rfm_ortho_truth.tif" --model "$o/ortho_affine.json" \
  --dem "$o/ortho_dem.tif" "${grid[@]}" -r near -et 0 -overwrite -q
for name in gdalwarp_refined gdalwarp_gcpfit rfm_ortho_refined rfm_ortho_truth; do
  gdal_translate -q -of PNG "$out/$name.tif" "$out/$name.png"
done
rm -f "$out"/*.png.aux.xml
bash "$root/scripts/ortho-demo.sh" "$out" > /dev/null
/usr/bin/python3 - "$out" <<'PY'
import sys
from osgeo import gdal
out = sys.argv[1]
truth = gdal.Open(f"{out}/rfm_ortho_truth.tif").ReadAsArray()
for name in ["gdalwarp_rpc", "rfm_ortho_refined", "gdalwarp_refined", "gdalwarp_gcpfit"]:
    a = gdal.Open(f"{out}/{name}.tif").ReadAsArray()
    same = (a == truth).mean() * 100
    print(f"  {name}: {same:.2f}% of the pixels equal the ortho through the true geometry")
PY
echo "  (gdalwarp_rpc: the image's RPC without the correction the GCPs found)"
echo "  quick-looks: $(cd "$out" && ls *.png | tr '\n' ' ')"
echo "Outputs are in $out"
