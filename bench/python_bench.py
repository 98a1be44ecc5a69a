"""rfm's Python module against GDAL's Python RPC transformer and rpcm on
numpy arrays: 1e6 random points (fixed seed) over the model's ground domain,
one thread, interleaved (rfm, peer, rfm, peer, ...), min/median/max of the
peer/rfm time ratios; then two threads projecting halves against one.

    python3 bench/python_bench.py [MODEL] [POINTS] [PAIRS]

Run it through bench/python_bench.sh, which sets OPENBLAS_NUM_THREADS=1 and
makes a venv with rpcm. Not run by CI. One-thread times are the calling
thread's CPU time (time.thread_time: the build machine is shared, and wall
time would include waiting for a core) of one call on arrays already in
memory; the two-thread line is wall time (time.perf_counter), which needs
two idle cores to mean anything.
"""
import statistics
import sys
import threading
import time

import numpy as np
from osgeo import gdal

import rfm

gdal.UseExceptions()


def timed(f, clock=time.thread_time):
    t0 = clock()
    r = f()
    return clock() - t0, r


def interleaved(name_a, a, name_b, b, pairs):
    ta, tb = [], []
    for _ in range(pairs):
        ta.append(timed(a)[0])
        tb.append(timed(b)[0])
    ratios = [y / x for x, y in zip(ta, tb)]
    print(f"  {name_a:34s} median {statistics.median(ta):8.4f} s")
    print(f"  {name_b:34s} median {statistics.median(tb):8.4f} s")
    print(f"  ratio {name_b} / {name_a}: min {min(ratios):.3g}x  median "
          f"{statistics.median(ratios):.3g}x  max {max(ratios):.3g}x")


def gdal_transformer(model, **options):
    ds = gdal.GetDriverByName("MEM").Create("", 1, 1)
    ds.SetMetadata(model.to_gdal_metadata(), "RPC")
    opts = ["METHOD=RPC"] + [f"{k}={v}" for k, v in options.items()]
    return ds, gdal.Transformer(ds, None, opts)


def main(path, n, pairs):
    model = rfm.read(path)
    d = model.ground_domain
    rng = np.random.default_rng(42)
    lon = rng.uniform(d[0], d[3], n)
    lat = rng.uniform(d[1], d[4], n)
    h = rng.uniform(d[2], d[5], n)
    pts = np.column_stack([lon, lat, h])
    with open("/proc/loadavg") as f:
        load = f.read().split()[0]
    print(f"model {path}, {n} points, {pairs} interleaved pairs, one thread; load average {load}")

    print("\nground -> image (numpy arrays in, numpy arrays out)")
    col, row = model.project(lon, lat, h)
    ds, t = gdal_transformer(model)
    got, ok = t.TransformPoints(1, pts)
    g = np.asarray(got)
    print(f"  max |rfm - GDAL| {np.max(np.hypot(g[:, 0] - col, g[:, 1] - row)):.3g} px")
    interleaved("rfm Model.project", lambda: model.project(lon, lat, h),
                "GDAL Transformer.TransformPoints", lambda: t.TransformPoints(1, pts), pairs)
    try:
        import rpcm
    except ImportError:
        print("  rpcm: not installed (bench/python_bench.sh makes a venv with it)")
    else:
        peer = rpcm.RPCModel(model.to_gdal_metadata(), dict_format="geotiff")
        pc, pr = peer.projection(lon, lat, h)
        # rpcm keeps RPC00B's centre convention; rfm is GDAL's corner one (+0.5).
        print(f"  max |rfm - (rpcm + 0.5)| "
              f"{np.max(np.hypot(np.asarray(pc) + 0.5 - col, np.asarray(pr) + 0.5 - row)):.3g} px")
        interleaved("rfm Model.project", lambda: model.project(lon, lat, h),
                    "rpcm RPCModel.projection", lambda: peer.projection(lon, lat, h), pairs)

    # Output buffers of a size seen before come from the module's cache of
    # freed ones; a size it does not hold yet pays fresh pages (page faults,
    # zeroing). Sizes 2 MiB apart are each new once.
    cold = []
    for m_k in (n - k * 262144 for k in range(1, 4)):
        if m_k < 131072:  # below 1 MiB: numpy's own allocation
            break
        cold.append(timed(lambda: model.project(lon[:m_k], lat[:m_k], h[:m_k]))[0] / m_k)
    warm = [timed(lambda: model.project(lon, lat, h))[0] / n for _ in range(5)]
    oc, orow = np.empty(n), np.empty(n)
    into = [timed(lambda: model.project(lon, lat, h, out=(oc, orow)))[0] / n for _ in range(5)]
    print(f"  rfm Model.project per point, median of 5: {1e9 * statistics.median(warm):.2f} ns;"
          f" out= arrays {1e9 * statistics.median(into):.2f} ns;"
          f" first call of a size (fresh output pages) "
          + (f"{1e9 * statistics.median(cold):.2f} ns" if cold else "-"))

    print("\nimage + height -> ground at equal accuracy (forward residual, px)")
    img = np.column_stack([col, row, h])
    x, y, _ = model.localize(col, row, h=h)
    c2, r2 = model.project(x, y, h)
    rfm_err = np.nanmax(np.hypot(c2 - col, r2 - row))
    # GDAL's threshold tightened until it is as accurate as rfm (or 1e-9).
    for threshold in (1e-6, 1e-7, 1e-8, 1e-9):
        ds, ti = gdal_transformer(model, RPC_PIXEL_ERROR_THRESHOLD=threshold,
                                  RPC_MAX_ITERATIONS=100)
        got, ok = ti.TransformPoints(0, img)
        g = np.asarray(got)
        c3, r3 = model.project(g[:, 0], g[:, 1], h)
        gdal_err = np.nanmax(np.hypot(c3 - col, r3 - row))
        if gdal_err <= max(rfm_err, 1e-9):
            break
    print(f"  rfm max residual {rfm_err:.3g} px; GDAL (threshold {threshold:g}) {gdal_err:.3g} px,"
          f" {np.count_nonzero(~np.asarray(ok, bool))} failed")
    interleaved("rfm Model.localize", lambda: model.localize(col, row, h=h),
                "GDAL TransformPoints (inverse)", lambda: ti.TransformPoints(0, img), pairs)

    # Four times the points: a 1e6-point call lasts ~10 ms, about what
    # starting threads and the machine's jitter cost.
    m = 4 * n
    print(f"\ntwo threads, each projecting one half, against one thread on all {m} points")
    lon = rng.uniform(d[0], d[3], m)
    lat = rng.uniform(d[1], d[4], m)
    h = rng.uniform(d[2], d[5], m)
    n, half_n = m, m // 2

    cpu = [0.0, 0.0]

    def one_half(k, s):
        t0 = time.thread_time()
        model.project(lon[s], lat[s], h[s])
        cpu[k] = time.thread_time() - t0

    def two_threads():
        ts = [threading.Thread(target=one_half, args=(k, s))
              for k, s in enumerate((slice(0, half_n), slice(half_n, n)))]
        for th in ts:
            th.start()
        for th in ts:
            th.join()

    # A warm-up of each: the first calls fault in the output pages.
    model.project(lon, lat, h)
    two_threads()
    one, two, one_cpu, two_cpu, two_sum = [], [], [], [], []
    for _ in range(max(pairs, 9)):
        t0, c0 = time.perf_counter(), time.thread_time()
        model.project(lon, lat, h)
        one.append(time.perf_counter() - t0)
        one_cpu.append(time.thread_time() - c0)
        two.append(timed(two_threads, time.perf_counter)[0])
        two_cpu.append(max(cpu))
        two_sum.append(sum(cpu))
    s = [a / b for a, b in zip(one, two)]
    print(f"  speed-up one / two threads: min {min(s):.3g}x  median {statistics.median(s):.3g}x"
          f"  max {max(s):.3g}x (wall time; needs two idle cores)")
    # The same runs in CPU time: the one-thread call against the slower of
    # the two halves (what two idle cores would give), and the CPU time both
    # halves took together against the one call (1 = no contention between
    # the threads: no lock, no allocation under the GIL, no shared page faults).
    s = [a / b for a, b in zip(one_cpu, two_cpu)]
    w = [b / a for a, b in zip(one_cpu, two_sum)]
    print(f"  speed-up one / slower half (CPU time): min {min(s):.3g}x  median "
          f"{statistics.median(s):.3g}x  max {max(s):.3g}x")
    print(f"  work of two halves / one call (CPU time): min {min(w):.3g}  median "
          f"{statistics.median(w):.3g}  max {max(w):.3g}")
    with open("/proc/loadavg") as f:
        print(f"  load average during the run: {f.read().split()[0]}")

    # The same split on arrays that stay in each core's cache: 2 x 8192
    # points (320 KiB of inputs and outputs per half, within a 512 KiB L2),
    # each thread projecting its half `reps` times into out= arrays. The
    # 4e6-point line above streams 160 MB a call from memory; this one shows
    # what the threads give when memory bandwidth is not the limit.
    k = 8192
    reps = 400
    halves = [(lon[j * k:(j + 1) * k], lat[j * k:(j + 1) * k], h[j * k:(j + 1) * k],
               (np.empty(k), np.empty(k))) for j in range(2)]

    def repeat(parts):
        for _ in range(reps):
            for x, y, z, o in parts:
                model.project(x, y, z, out=o)

    def two_small():
        ts = [threading.Thread(target=repeat, args=([part],)) for part in halves]
        for th in ts:
            th.start()
        for th in ts:
            th.join()

    repeat(halves)
    two_small()
    s = []
    for _ in range(max(pairs, 9)):
        t1 = timed(lambda: repeat(halves), time.perf_counter)[0]
        t2 = timed(two_small, time.perf_counter)[0]
        s.append(t1 / t2)
    print(f"  in cache: 2 x {k} points, {reps} calls per half (out= arrays), speed-up one / two "
          f"threads: min {min(s):.3g}x  median {statistics.median(s):.3g}x  max {max(s):.3g}x"
          f" (wall time)")
    with open("/proc/loadavg") as f:
        print(f"  load average after the in-cache line: {f.read().split()[0]}")

if __name__ == "__main__":
    default = f"{__file__.rsplit('/', 2)[0]}/../shared/data/rpc/shareloc/wv3_20.NTF"
    path = sys.argv[1] if len(sys.argv) > 1 else default
    main(path, int(float(sys.argv[2])) if len(sys.argv) > 2 else 1_000_000,
         int(sys.argv[3]) if len(sys.argv) > 3 else 5)
