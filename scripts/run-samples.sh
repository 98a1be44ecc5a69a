#!/usr/bin/env bash
# The main job on the bundled samples: installs what is needed, builds, then
#   1. fits an RFM to each rigorous sample model (Gong & Zhang's
#      terrain-independent scheme) and prints the accuracy tables,
#   2. describes each fitted model (rfm info) and converts it between formats,
#   3. attaches it to an image of the sensor's size and checks that GDAL's own
#      RPC transformer (gdaltransform -rpc) reproduces rfm's evaluation.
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
echo "Outputs are in $out"
