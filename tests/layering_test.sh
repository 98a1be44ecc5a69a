#!/usr/bin/env bash
# The layering check passes on the tree and fails, naming the line, on a copy
# with one deliberately upward include (model -> fit) and one private header
# included by a public one.
set -euo pipefail
root=$1
python3 "$root/scripts/check-layers.py" "$root"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/scripts"
cp -r "$root/core" "$root/converter" "$root/plugin" "$tmp/"
echo '#include "rfm/fit/rfm_fit.hpp"' >> "$tmp/core/src/model/rfm_model.cpp"
echo '#include "util/proj_handles.hpp"' >> "$tmp/core/include/rfm/terrain/dem.hpp"
if out=$(python3 "$root/scripts/check-layers.py" "$tmp" 2>&1); then
  echo "the check passed a tree with upward includes:"; echo "$out"; exit 1
fi
grep -q "core/src/model/rfm_model.cpp:[0-9]*: model (rank 1) includes rfm/fit/rfm_fit.hpp of the higher layer fit" <<<"$out" ||
  { echo "upward include not reported:"; echo "$out"; exit 1; }
grep -q "core/include/rfm/terrain/dem.hpp:[0-9]*: a public header includes the private util/proj_handles.hpp" <<<"$out" ||
  { echo "private include not reported:"; echo "$out"; exit 1; }
echo "layering check ok (fails on the planted includes)"
