#!/bin/sh
# One row of bench/run-all.sh: rfm ortho against gdalwarp on the QuickBird-2
# crop of ../shared/data, an N x N output grid in EPSG:4326, nearest
# neighbour, GeoTIFF, one thread on both sides, interleaved (bench/ab.py).
#   bench/ortho_row.sh KIND N [BUILD_DIR] [PAIRS]
# KIND:
#   dem     DEM heights (synthetic 1" DEM), -et 0.01 on both sides
#   exact   DEM heights, -et 0 on both sides (exact mapping per pixel)
#   height  a constant height (703 m), -et 0.01 on both sides
#   bilinear  as dem with -r bilinear on both sides: rfm warps through
#           GDAL's warp kernel there (its own kernel does nearest only)
#   floor   rfm ortho with the DEM (-et 0.01) against gdalwarp of the same
#           image with a plain geotransform (no sensor model): the warp's cost
#           without any geometry
# The note gives each side's largest distance from its exact mapping (rfm
# with its defaults: bisection from 256-pixel intervals, terrain mode with
# a DEM).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
kind=$1
n=$2
build=${3:-$here/../build}
pairs=${4:-3}
work=/tmp/rfm_bench_ortho_$n
helper=$build/bench/ortho_error_bench
rfm=$build/converter/rfm
set -- $("$helper" scene "$work" "$n" "$here/../../shared/data/rpc/orthority/qb2_basic1b.tif")
image=$1
shift
grid="$* -r near -overwrite -q"
te="$2 $3 $4 $5"
dem=$work/dem.tif
case $kind in
  dem)
    ours="$rfm ortho $image $work/r.tif --dem $dem -et 0.01 $grid"
    peer="gdalwarp -rpc -to RPC_DEM=$dem -et 0.01 $grid $image $work/g.tif"
    note=$("$helper" error "$image" "$dem" 0.01 256 $te "$n" terrain)
    label="ortho DEM ${n}², -et 0.01";;
  bilinear)
    bgrid=$(echo "$grid" | sed 's/-r near/-r bilinear/')
    ours="$rfm ortho $image $work/r.tif --dem $dem -et 0.01 $bgrid"
    peer="gdalwarp -rpc -to RPC_DEM=$dem -et 0.01 $bgrid $image $work/g.tif"
    note="bilinear: GDAL's warp kernel on both sides"
    label="ortho DEM ${n}², -et 0.01, bilinear";;
  exact)
    ours="$rfm ortho $image $work/r.tif --dem $dem -et 0 $grid"
    peer="gdalwarp -rpc -to RPC_DEM=$dem -et 0 $grid $image $work/g.tif"
    note="both exact per pixel"
    label="ortho DEM ${n}², -et 0 (exact)";;
  height)
    ours="$rfm ortho $image $work/r.tif --height 703 -et 0.01 $grid"
    peer="gdalwarp -rpc -to RPC_HEIGHT=703 -et 0.01 $grid $image $work/g.tif"
    note=$("$helper" error "$image" height=703 0.01 256 $te "$n")
    label="ortho constant height ${n}², -et 0.01";;
  floor)
    ours="$rfm ortho $image $work/r.tif --dem $dem -et 0.01 $grid"
    peer="gdalwarp $grid $work/floor.vrt $work/f.tif"
    note="peer: gdalwarp with a plain geotransform (the floor)"
    label="ortho DEM ${n}² vs floor";;
  *) echo "unknown KIND $kind" >&2; exit 2;;
esac
exec python3 "$here/ab.py" "$label" "$pairs" "$ours" "$peer" "$note"
