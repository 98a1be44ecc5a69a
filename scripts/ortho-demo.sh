#!/usr/bin/env bash
# Orthorectifies the sample (samples/ortho) with gdalwarp -rpc and with rfm
# ortho (standard RPC, and the affine-corrected model as a warped VRT read
# through the plugin), and writes PNG quick-looks into OUT_DIR (default out/).
#   scripts/ortho-demo.sh [OUT_DIR]        (BUILD_DIR defaults to build/)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build}
rfm=$build/converter/rfm
out=${1:-$root/out}
s=$root/samples/ortho
if [[ ! -x $rfm || ! -f $build/gdalplugins/gdal_RFM.so ]]; then
  echo "ortho-demo: build first: cmake -S . -B build -G Ninja && cmake --build build" >&2
  exit 1
fi
export GDAL_DRIVER_PATH=$build/gdalplugins
mkdir -p "$out"
grid=(-te 6.9925 44.9965 7.0075 45.0035 -tr 0.00002 0.00002)

gdal_translate -q -of PNG "$s/ortho_image.tif" "$out/source.png"
gdalwarp -q -overwrite -rpc -to "RPC_DEM=$s/ortho_dem.tif" "${grid[@]}" -r near \
  "$s/ortho_image.tif" "$out/gdalwarp_rpc.tif"
"$rfm" ortho "$s/ortho_image.tif" "$out/rfm_rpc.tif" --dem "$s/ortho_dem.tif" "${grid[@]}" \
  -r near -overwrite -q
"$rfm" ortho "$s/ortho_image.tif" "$out/rfm_affine.vrt" --model "$s/ortho_affine.json" \
  --dem "$s/ortho_dem.tif" "${grid[@]}" -of VRT -overwrite -q
"$rfm" ortho "$s/ortho_image.tif" "$out/rfm_height500.tif" --height 500 "${grid[@]}" \
  -overwrite -q
for name in gdalwarp_rpc rfm_rpc rfm_height500; do
  gdal_translate -q -of PNG "$out/$name.tif" "$out/$name.png"
done
# Read through GDAL, i.e. through the plugin's transformer.
gdal_translate -q -of PNG "$out/rfm_affine.vrt" "$out/rfm_affine_vrt.png"
rm -f "$out"/*.png.aux.xml
echo "ortho-demo: wrote $(ls "$out"/*.png | wc -l) quick-looks into $out:"
ls -1 "$out"/*.png
