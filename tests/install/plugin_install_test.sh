#!/usr/bin/env bash
# gdal_RFM.so installs where GDAL looks for plugins by itself.
#  1. `DESTDIR=... cmake --install` puts it under the folder the system GDAL
#     searches (the path compiled into libgdal), with a RUNPATH that finds
#     the installed librfmcore.so.
#  2. Where mount namespaces are allowed (root, as in CI): a throwaway
#     /usr/local and plugin folder (tmpfs over them, seen by this process
#     only), a plain `cmake --install` with the default options, and
#     `env -u GDAL_DRIVER_PATH gdalinfo -checksum` on a plugin VRT gives the
#     checksum it gives with GDAL_DRIVER_PATH=build/gdalplugins; before the
#     install the same command fails.
set -euo pipefail
build=$(cd "$1" && pwd); src=$(cd "$2" && pwd)
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cache() { sed -n "s/^$1:[A-Z]*=//p" "$build/CMakeCache.txt"; }
prefix=$(cache CMAKE_INSTALL_PREFIX); plugindir=$(cache RFM_GDAL_PLUGIN_DIR)
libgdal=$(ldd "$(command -v gdalinfo)" | awk '/libgdal\.so/ {print $3}')
gdal_dir=$(grep -a -o '/[^[:space:][:cntrl:]]*/gdalplugins' "$(readlink -f "$libgdal")" | head -1)
echo "GDAL searches $gdal_dir; the plugin installs into $plugindir"
[ "$plugindir" = "$gdal_dir" ] || { echo "RFM_GDAL_PLUGIN_DIR is not GDAL's folder"; exit 1; }

DESTDIR="$tmp/root" cmake --install "$build" >/dev/null
so="$tmp/root$plugindir/gdal_RFM.so"
test -f "$so" || { echo "no $so"; exit 1; }
readelf -d "$so" | grep -q "RUNPATH.*\[$prefix/lib" || { echo "RUNPATH misses $prefix/lib"; readelf -d "$so" | grep -i path; exit 1; }

vrt="$tmp/plugin.vrt"
GDAL_DRIVER_PATH="$build/gdalplugins" "$build/converter/rfm" ortho -q "$src/samples/ortho/ortho_image.tif" \
  "$vrt" --model "$src/samples/ortho/ortho_affine.json" --dem "$src/samples/ortho/ortho_dem.tif" -of VRT
grep -q RFMApproxTransformer "$vrt" || { echo "the VRT does not use the plugin's transformer"; exit 1; }
want=$(GDAL_DRIVER_PATH="$build/gdalplugins" gdalinfo -checksum "$vrt" | grep Checksum)

if ! unshare -m true 2>/dev/null || [ ! -d "$prefix" ] || [ ! -d "$plugindir" ]; then
  echo "install ok (DESTDIR); no mount namespace here, the system-install check did not run"
  exit 0
fi
# The namespace sees tmpfs over $prefix and $plugindir (GDAL's own files of
# the folder copied in); nothing outside it changes.
mkdir -p "$tmp/plugins-before"
cp -a "$plugindir/." "$tmp/plugins-before/"
unshare -m bash -euo pipefail -c '
  mount --make-rprivate / 2>/dev/null || true
  mount -t tmpfs tmpfs "$1"; mount -t tmpfs tmpfs "$2"
  mountpoint -q "$1" && mountpoint -q "$2"
  cp -a "$3/." "$2/"
  if env -u GDAL_DRIVER_PATH gdalinfo -checksum "$5" >/dev/null 2>&1; then
    echo "the VRT opened before the install"; exit 1; fi
  cmake --install "$4" >/dev/null
  got=$(env -u GDAL_DRIVER_PATH gdalinfo -checksum "$5" | grep Checksum)
  [ "$got" = "$6" ] || { echo "after cmake --install: \"$got\", want \"$6\""; exit 1; }
  echo "cmake --install (prefix $1): env -u GDAL_DRIVER_PATH gdalinfo -checksum opens the plugin VRT:"
  echo "$got"
' _ "$prefix" "$plugindir" "$tmp/plugins-before" "$build" "$vrt" "$want"
echo "install ok"
