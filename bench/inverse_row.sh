#!/bin/sh
# One row of bench/run-all.sh: image + height -> ground for N points of the
# WorldView-3 RPC of ../shared/data, end to end through the command lines:
# rfm eval --inverse against gdaltransform -rpc (GDAL's RPC transformer), the
# same text in and out, one thread, interleaved (bench/ab.py). At 1,000 points
# this is mostly each tool's set-up; at 1,000,000 the text I/O is part of both.
#   bench/inverse_row.sh N [BUILD_DIR] [PAIRS]
set -eu
here=$(cd "$(dirname "$0")" && pwd)
n=$1
build=${2:-$here/../build}
pairs=${3:-3}
model=$here/../../shared/data/rpc/shareloc/wv3_20.NTF
work=/tmp/rfm_bench_inverse
mkdir -p "$work"
pts=$work/points_$n.txt
# Points over the image at heights across the model's range (fixed seed).
python3 - "$n" > "$pts" <<'PY'
import random, sys
r = random.Random(12)
for _ in range(int(sys.argv[1])):
    print(f"{r.uniform(0, 2000):.6f} {r.uniform(0, 2000):.6f} {r.uniform(0, 500):.3f}")
PY
ours="$build/converter/rfm eval $model --inverse < $pts > $work/r.txt"
peer="gdaltransform -rpc -to RPC_PIXEL_ERROR_THRESHOLD=1e-6 $model < $pts > $work/g.txt"
# Both sides' largest forward residual, in pixels, on the first 2,000 points.
note=$(python3 "$here/inverse_residual.py" "$build" "$model" "$pts" "$ours" "$peer")
exec python3 "$here/ab.py" "inverse ${n} points (CLI)" "$pairs" "$ours" "$peer" "$note"
