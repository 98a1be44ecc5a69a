#!/usr/bin/env bash
# Installs the build tree into a temporary prefix, builds a consumer with
# find_package(rfm), and checks what it and the installed rfm tool print.
set -euo pipefail
build=$1; here=$(cd "$(dirname "$0")" && pwd); rpb=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
# DESTDIR keeps every file, the plugin in GDAL's own folder included, inside $tmp.
prefix=$(sed -n 's/^CMAKE_INSTALL_PREFIX:PATH=//p' "$build/CMakeCache.txt")
DESTDIR="$tmp/root" cmake --install "$build" >/dev/null
mkdir -p "$tmp/prefix" && mv "$tmp/root$prefix"/* "$tmp/prefix/"
cmake -S "$here" -B "$tmp/consumer" -G Ninja -DCMAKE_PREFIX_PATH="$tmp/prefix" >/dev/null
cmake --build "$tmp/consumer" >/dev/null
got=$(LD_LIBRARY_PATH="$tmp/prefix/lib" "$tmp/consumer/c" "$rpb")
# md_dg.RPB at its offsets: SAMP_OFF + SAMP_SCALE*SAMP_NUM[0]/SAMP_DEN[0] + 0.5, likewise the line.
want=$(echo "12.5798 41.8791 95" | "$tmp/prefix/bin/rfm" eval "$rpb" | awk '{printf "%.6f %.6f", $1, $2}')
[ "$got" = "$want" ] || { echo "consumer printed '$got', installed rfm '$want'"; exit 1; }
[ "$got" = "848.263922 806.702140" ] || { echo "unexpected '$got'"; exit 1; }
test -f "$tmp/prefix/include/rfm/model/rfm_model.hpp"
test -f "$tmp/prefix/include/rfm/version.hpp"
# Private headers stay inside the library.
! test -e "$tmp/prefix/include/rfm/formats/rpb_format.hpp"
! test -e "$tmp/prefix/include/rfm/util/proj_handles.hpp"
# The Python module, when built, lands in the prefix's site-packages and
# finds the installed core library.
for pkg in "$tmp"/prefix/lib/python3*/*-packages/rfm; do
  [ -d "$pkg" ] || continue
  py=$(PYTHONPATH=$(dirname "$pkg") /usr/bin/python3 -c \
    "import rfm; c, r = rfm.read('$rpb').project(12.5798, 41.8791, 95); print(f'{c:.6f} {r:.6f}')")
  [ "$py" = "$want" ] || { echo "installed Python module printed '$py', rfm '$want'"; exit 1; }
done
echo "install ok: $got"
