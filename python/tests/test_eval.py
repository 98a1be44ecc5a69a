"""Model.project and Model.localize against `rfm eval` and GDAL's RPC
transformer: shapes and broadcasting, NaN failures, status codes, DEMs, and
the GIL released while they run."""

import sys
import threading

import numpy as np
import pytest
from osgeo import gdal, osr

import rfm
from conftest import DG_RPB, ORTHO_DIR, cli, cli_eval

gdal.UseExceptions()


def ground_grid(m, n=7):
    d = m.ground_domain
    lon, lat, h = np.meshgrid(np.linspace(d[0], d[3], n), np.linspace(d[1], d[4], n),
                              np.linspace(d[2], d[5], 3), indexing="ij")
    return lon.ravel(), lat.ravel(), h.ravel()


def image_grid(m, n=7):
    c0, r0, c1, r1 = m.image_domain
    col, row = np.meshgrid(np.linspace(c0, c1, n), np.linspace(r0, r1, n), indexing="ij")
    return col.ravel(), row.ravel()


def test_scalar_project_prints_the_numbers_of_rfm_eval(dg):
    got = dg.project(12.5798, 41.8791, 95)
    assert isinstance(got, tuple) and all(isinstance(v, float) for v in got)
    line = cli("eval", DG_RPB, stdin="12.5798 41.8791 95\n").stdout.split()
    assert [repr(v) for v in got] == line


def test_project_equals_rfm_eval_and_gdal(dg):
    lon, lat, h = ground_grid(dg)
    col, row = dg.project(lon, lat, h)
    want = np.array(cli_eval(DG_RPB, zip(lon, lat, h)))
    # The batch kernel and the CLI round differently by ulps of the image
    # offsets (thousands of pixels: 4.5e-13 px each), which near row 0 is more
    # than 1e-13 of the value: hence the absolute part.
    np.testing.assert_allclose(col, want[:, 0], rtol=1e-13, atol=1e-11)
    np.testing.assert_allclose(row, want[:, 1], rtol=1e-13, atol=1e-11)
    # GDAL's RPC transformer (ground -> image is its inverse direction).
    mem = gdal.GetDriverByName("MEM").Create("", 10, 10)
    mem.SetMetadata(dg.to_gdal_metadata(), "RPC")
    t = gdal.Transformer(mem, None, ["METHOD=RPC"])
    pts, ok = t.TransformPoints(1, list(zip(lon, lat, h)))
    pts = np.array(pts)
    assert all(ok)
    np.testing.assert_allclose(col, pts[:, 0], atol=1e-6, rtol=0)
    np.testing.assert_allclose(row, pts[:, 1], atol=1e-6, rtol=0)


def test_localize_equals_rfm_eval_inverse_and_round_trips(dg):
    col, row = image_grid(dg)
    h = np.full_like(col, 120.0)
    lon, lat, hh = dg.localize(col, row, h=h)
    want = np.array(cli_eval(DG_RPB, zip(col, row, h), "--inverse"))
    np.testing.assert_allclose(lon, want[:, 0], atol=1e-10, rtol=0)
    np.testing.assert_allclose(lat, want[:, 1], atol=1e-10, rtol=0)
    np.testing.assert_array_equal(hh, h)
    c2, r2 = dg.project(lon, lat, hh)
    assert np.max(np.hypot(c2 - col, r2 - row)) < 1e-6


def test_broadcasting_and_shapes(dg):
    lon = np.linspace(12.56, 12.60, 5).reshape(5, 1)
    lat = np.linspace(41.87, 41.89, 4).reshape(1, 4)
    col, row = dg.project(lon, lat, 100.0)
    assert col.shape == row.shape == (5, 4) and col.dtype == np.float64
    for i in range(5):
        for j in range(4):
            c, r = dg.project(float(lon[i, 0]), float(lat[0, j]), 100.0)
            assert col[i, j] == pytest.approx(c, rel=1e-14)
            assert row[i, j] == pytest.approx(r, rel=1e-14)
    # Heights broadcast too; int and list inputs become float64.
    c3, _ = dg.project([12.58, 12.59], 41.88, np.array([[0], [100], [200]]))
    assert c3.shape == (3, 2)
    lon2, lat2, h2 = dg.localize(np.array([[100, 200], [300, 400]]), 500, h=[0, 50])
    assert lon2.shape == lat2.shape == h2.shape == (2, 2)
    assert np.all(h2 == [[0, 50], [0, 50]])
    empty = dg.project(np.zeros(0), np.zeros(0), 0.0)
    assert empty[0].shape == (0,)
    with pytest.raises(rfm.UsageError):
        dg.project(np.zeros(3), np.zeros(4), 0.0)


def test_failures_are_nan_with_a_status(dg):
    lon = np.array([12.58, np.nan, 12.58])
    col, row, status = dg.project(lon, 41.88, 100.0, return_status=True)
    assert np.isfinite(col[0]) and np.isnan(col[1]) and np.isnan(row[1])
    assert list(status) == [0, 1, 0]
    # Inverse: NaN input, and a point far outside the domain.
    c = np.array([500.0, np.nan, 1e9])
    lon, lat, h, s = dg.localize(c, 500.0, h=100.0, return_status=True)
    assert s[0] == 0 and np.isfinite(lon[0])
    assert rfm.INVERSE_STATUS[s[1]] == "invalid input" or s[1] == 1
    assert np.isnan(lon[1]) and np.isnan(lat[1]) and np.isnan(h[1])
    assert s[2] != 0 and np.isnan(lon[2])
    # The CLI says the same points failed.
    got = cli_eval(DG_RPB, [(1e9, 500.0, 100.0)], "--inverse")
    assert got == [None]


def test_localize_needs_h_or_dem(dg):
    with pytest.raises(rfm.UsageError):
        dg.localize(1.0, 2.0)
    with pytest.raises(rfm.UsageError):
        dg.localize(1.0, 2.0, h=0.0, dem="x.tif")


@pytest.fixture
def plane_dem(tmp_path):
    """A sloped plane around md_dg's scene: 40 m + 900 m per degree east."""
    path = str(tmp_path / "plane.tif")
    w, hgt = 200, 150
    x0, y0, dx, dy = 12.53, 41.92, 0.0005, -0.0005
    ds = gdal.GetDriverByName("GTiff").Create(path, w, hgt, 1, gdal.GDT_Float32)
    ds.SetGeoTransform([x0, dx, 0, y0, 0, dy])
    srs = osr.SpatialReference()
    srs.ImportFromEPSG(4326)
    ds.SetProjection(srs.ExportToWkt())
    lon = x0 + (np.arange(w) + 0.5) * dx
    ds.GetRasterBand(1).WriteArray(np.tile(40.0 + 900.0 * (lon - x0), (hgt, 1)).astype(np.float32))
    ds = None
    return path


def test_localize_on_a_dem_equals_rfm_eval(dg, plane_dem):
    col, row = image_grid(dg, 5)
    lon, lat, h, s = dg.localize(col, row, dem=plane_dem, return_status=True)
    assert np.all(s == 0)
    want = np.array(cli_eval(DG_RPB, zip(col, row), "--inverse", "--dem", plane_dem))
    np.testing.assert_allclose(lon, want[:, 0], atol=1e-9, rtol=0)
    np.testing.assert_allclose(lat, want[:, 1], atol=1e-9, rtol=0)
    np.testing.assert_allclose(h, want[:, 2], atol=1e-5, rtol=0)
    # On the plane, and the image point comes back.
    np.testing.assert_allclose(h, 40.0 + 900.0 * (lon - 12.53), atol=0.01)
    c2, r2 = dg.project(lon, lat, h)
    assert np.max(np.hypot(c2 - col, r2 - row)) < 1e-4
    # Off the DEM: NaN and the intersection's reason.
    lon, lat, h, s = dg.localize(np.array([-1e5]), np.array([0.0]), dem=plane_dem,
                                 return_status=True)
    assert np.isnan(lon[0]) and s[0] != 0 and rfm.INTERSECTION_STATUS[s[0]]
    # DEM options reach the reader; unknown ones are refused by name.
    lon_c, _, _ = dg.localize(col, row, dem=plane_dem, interpolation="cubic")
    np.testing.assert_allclose(lon_c, want[:, 0], atol=1e-7)
    with pytest.raises(rfm.UsageError) as e:
        dg.localize(col, row, dem=plane_dem, interpolaton="cubic")
    assert e.value.key == "interpolaton"


def test_affine_corrected_model_goes_through_the_rfm_transformer():
    path = str(ORTHO_DIR / "ortho_affine.json")
    m = rfm.read(path)
    plain = rfm.read(str(ORTHO_DIR / "ortho_image.RPB"))
    lon, lat, h = ground_grid(m, 4)
    col, row = m.project(lon, lat, h)
    want = np.array(cli_eval(path, zip(lon, lat, h)))
    np.testing.assert_allclose(col, want[:, 0], rtol=1e-13)
    np.testing.assert_allclose(row, want[:, 1], rtol=1e-13)
    c_plain, _ = plain.project(lon, lat, h)
    assert np.max(np.abs(c_plain - col)) > 1.0  # the correction is applied
    x, y, z = m.localize(col, row, h=h)
    np.testing.assert_allclose(x, lon, atol=1e-9)
    np.testing.assert_allclose(y, lat, atol=1e-9)
    dem = str(ORTHO_DIR / "ortho_dem.tif")
    ci, ri = image_grid(m, 4)
    got = m.localize(ci, ri, dem=dem)
    want = np.array(cli_eval(path, zip(ci, ri), "--inverse", "--dem", dem))
    np.testing.assert_allclose(got[0], want[:, 0], atol=1e-9)
    np.testing.assert_allclose(got[2], want[:, 2], atol=1e-4)


def test_out_arrays_receive_the_results(dg):
    lon, lat, h = (a.reshape(7, 7, 3)[:3, :4, 0].copy() for a in ground_grid(dg))
    want = dg.project(lon, lat, h)
    col, row = np.full((3, 4), -1.0), np.full((3, 4), -1.0)
    got = dg.project(lon, lat, h, out=(col, row))
    assert got[0] is col and got[1] is row
    np.testing.assert_array_equal(col, want[0])
    np.testing.assert_array_equal(row, want[1])
    c, r, status = dg.project(lon, lat, h, return_status=True, out=(col, row))
    assert c is col and status.shape == (3, 4) and not status.any()
    # In place: the outputs may be the inputs.
    x, y = lon.copy(), lat.copy()
    dg.project(x, y, h, out=(x, y))
    np.testing.assert_array_equal(x, want[0])
    np.testing.assert_array_equal(y, want[1])
    readonly = np.zeros((3, 4))
    readonly.flags.writeable = False
    bad = [(np.zeros((3, 4), np.float32), row), (np.zeros(12), row),
           (np.zeros((4, 3)).T, row), (readonly, row), (col, col), (col,)]
    for out in bad:
        with pytest.raises(rfm.UsageError):
            dg.project(lon, lat, h, out=out)


def test_large_outputs_are_distinct_and_failures_found_in_every_chunk(dg):
    """Outputs of 1 MiB and more come from a cache of freed buffers: a result
    still alive is never handed out again, and a reused buffer holds the new
    numbers. Failures anywhere in the 4096-point chunks become NaN."""
    rng = np.random.default_rng(3)
    d = dg.ground_domain
    n = 300_000
    lon = rng.uniform(d[0], d[3], n)
    lat = rng.uniform(d[1], d[4], n)
    h = rng.uniform(d[2], d[5], n)
    first = dg.project(lon, lat, h)
    kept = [a.copy() for a in first]
    second = dg.project(lon[::-1].copy(), lat, h)
    for a in first:
        for b in second:
            assert not np.shares_memory(a, b)
    np.testing.assert_array_equal(first[0], kept[0])
    np.testing.assert_array_equal(first[1], kept[1])
    del first, second
    again = dg.project(lon, lat, h)
    np.testing.assert_array_equal(again[0], kept[0])
    np.testing.assert_array_equal(again[1], kept[1])
    # Non-finite inputs at a chunk's first, middle and last point and the
    # array's last one.
    bad = [0, 4095, 4096, 10_000, 150_001, n - 1]
    lon2 = lon.copy()
    lon2[bad[:3]] = np.nan
    lon2[bad[3:]] = np.inf
    col, row, status = dg.project(lon2, lat, h, return_status=True)
    assert sorted(np.flatnonzero(status)) == bad
    assert np.isnan(col[bad]).all() and np.isnan(row[bad]).all()
    good = np.ones(n, bool)
    good[bad] = False
    np.testing.assert_array_equal(col[good], kept[0][good])
    np.testing.assert_array_equal(row[good], kept[1][good])


def test_threads_give_the_results_of_one_call(dg):
    from concurrent.futures import ThreadPoolExecutor
    rng = np.random.default_rng(1)
    d = dg.ground_domain
    n = 200_000
    lon = rng.uniform(d[0], d[3], n)
    lat = rng.uniform(d[1], d[4], n)
    h = rng.uniform(d[2], d[5], n)
    one = dg.project(lon, lat, h)
    with ThreadPoolExecutor(2) as ex:
        halves = list(ex.map(lambda s: dg.project(lon[s], lat[s], h[s]),
                             [slice(0, n // 2), slice(n // 2, n)]))
    np.testing.assert_array_equal(np.concatenate([halves[0][0], halves[1][0]]), one[0])
    np.testing.assert_array_equal(np.concatenate([halves[0][1], halves[1][1]]), one[1])


@pytest.mark.parametrize("call", ["project", "localize"])
def test_the_gil_is_released(dg, call):
    """With a 10 s switch interval a thread holding the GIL is never
    interrupted: the main thread can count only if the call released it."""
    n = 1_000_000 if call == "project" else 200_000
    lon = np.full(n, 12.58)
    lat, hgt, px = np.full(n, 41.88), np.full(n, 100.0), np.full(n, 500.0)
    counter = [0]
    seen = []
    started, finished = threading.Event(), threading.Event()

    def work():
        started.set()
        if call == "project":
            dg._m.project(lon, lat, hgt, False)
        else:
            dg._m.localize(px, px, hgt)
        seen.append(counter[0])
        finished.set()

    old = sys.getswitchinterval()
    sys.setswitchinterval(10.0)
    try:
        t = threading.Thread(target=work)
        t.start()
        started.wait()
        while not finished.wait(0.0002):
            counter[0] += 1
        t.join()
    finally:
        sys.setswitchinterval(old)
    assert seen[0] > 0
