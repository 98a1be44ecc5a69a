"""fit_sensor, fit_gcps, refine and ortho against the same jobs run by the
rfm command: the same reports, the same files, byte for byte."""

import concurrent.futures
import json

import numpy as np
import pytest
from osgeo import gdal

import rfm
from conftest import DG_RPB, ORTHO_DIR, cli, cli_json, sample

gdal.UseExceptions()


def without(d, *keys):
    return {k: v for k, v in d.items() if k not in keys}


def test_fit_sensor_equals_rfm_fit(tmp_path):
    model = sample("spot_pushbroom.json")
    dem = sample("spot_dem.tif")
    want = cli_json("fit", "--model", model, "--dem", dem, "-o", tmp_path / "cli.RPB", "--json")
    fitted, report = rfm.fit_sensor(model, dem=dem, output=tmp_path / "py.RPB")
    assert without(report, "outputs") == without(want, "outputs")
    assert report["outputs"] == [str(tmp_path / "py.RPB")]
    assert (tmp_path / "py.RPB").read_bytes() == (tmp_path / "cli.RPB").read_bytes()
    # The RPB holds no validity box (MIN_LONG ...); everything else is the same.
    box = ("MIN_LONG", "MAX_LONG", "MIN_LAT", "MAX_LAT")
    assert without(fitted.to_gdal_metadata(), *box) == \
        rfm.read(tmp_path / "cli.RPB").to_gdal_metadata()
    # Options map onto the library's fields; no output: only returned.
    m2, r2 = rfm.fit_sensor(model, dem=dem, order=2, denominator="common", control_grid=8)
    assert (m2.order, m2.denominator, r2["order"], r2["outputs"]) == (2, "common", 2, [])


def test_fit_sensor_option_errors():
    with pytest.raises(rfm.UsageError) as e:
        rfm.fit_sensor(sample("spot_pushbroom.json"), dem=sample("spot_dem.tif"), ordr=2)
    assert "ordr" in str(e.value) and "order" in str(e.value)
    with pytest.raises(rfm.UsageError):
        rfm.fit_sensor(sample("spot_pushbroom.json"))  # no heights
    with pytest.raises(rfm.UsageError):
        rfm.fit_sensor(sample("spot_pushbroom.json"), dem=sample("spot_dem.tif"),
                       denominator="sometimes")


def test_fit_sensor_progress_is_called_and_can_cancel():
    seen = []
    rfm.fit_sensor(sample("spot_pushbroom.json"), dem=sample("spot_dem.tif"),
                   progress=lambda f, msg: seen.append(f))
    assert seen and seen[-1] == pytest.approx(1.0, abs=1e-3)
    with pytest.raises(rfm.Error):
        rfm.fit_sensor(sample("spot_pushbroom.json"), dem=sample("spot_dem.tif"),
                       progress=lambda f, msg: False)


@pytest.fixture
def dg_gcps(tmp_path):
    """GCPs of md_dg at four heights, exact, as arrays and as a CSV file;
    every fifth a check point."""
    m = rfm.read(DG_RPB)
    c0, r0, c1, r1 = m.image_domain
    d = m.ground_domain
    col, row, h = np.meshgrid(np.linspace(c0 + 10, c1 - 10, 8), np.linspace(r0 + 10, r1 - 10, 8),
                              np.linspace(d[2], d[5], 4), indexing="ij")
    lon, lat, h = m.localize(col.ravel(), row.ravel(), h=h.ravel())
    col, row = m.project(lon, lat, h)
    ids = [f"p{i}" for i in range(len(col))]
    check = np.arange(len(col)) % 5 == 0
    path = tmp_path / "gcps.csv"
    with open(path, "w") as f:
        f.write("id,col,row,lon,lat,h,check\n")
        for i in range(len(col)):
            f.write(f"{ids[i]},{col[i]!r},{row[i]!r},{lon[i]!r},{lat[i]!r},{h[i]!r},"
                    f"{int(check[i])}\n")
    arrays = dict(col=col, row=row, lon=lon, lat=lat, h=h, id=ids, check=check)
    return path, arrays


def test_fit_gcps_equals_rfm_fit_gcps(tmp_path, dg_gcps):
    path, arrays = dg_gcps
    want = cli_json("fit", "--gcps", path, "-o", tmp_path / "cli.RPB", "--json")
    model, report = rfm.fit_gcps(path, outputs=[tmp_path / "py.RPB"])
    assert without(report, "outputs") == without(want, "outputs")
    assert (tmp_path / "py.RPB").read_bytes() == (tmp_path / "cli.RPB").read_bytes()
    # The same points as arrays: the same model.
    m2, r2 = rfm.fit_gcps(arrays, name=str(path))
    assert m2.to_gdal_metadata() == model.to_gdal_metadata()
    assert r2["report"]["fit"]["variants"] == report["report"]["fit"]["variants"]
    # It reproduces the model the GCPs came from.
    dg = rfm.read(DG_RPB)
    c1 = np.array(model.project(arrays["lon"], arrays["lat"], arrays["h"]))
    c0 = np.array(dg.project(arrays["lon"], arrays["lat"], arrays["h"]))
    assert np.max(np.abs(c1 - c0)) < 1e-3


def test_fit_gcps_auto_order_and_errors(dg_gcps):
    _, a = dg_gcps
    model, report = rfm.fit_gcps(a, order="auto", denominator="auto")
    assert report["order"] in (1, 2, 3)
    few = {k: v[:5] for k, v in a.items()}
    with pytest.raises(rfm.Error) as e:
        rfm.fit_gcps(few)
    assert e.value.kind in ("usage", "invalid-content", "numerical")
    bad = dict(a, col=np.where(np.arange(len(a["col"])) == 3, np.nan, a["col"]))
    with pytest.raises(rfm.InvalidContentError) as e:
        rfm.fit_gcps(bad)
    assert "p3" in str(e.value)
    with pytest.raises(rfm.UsageError):
        rfm.fit_gcps({"col": [1.0]})


def test_refine_equals_rfm_refine(tmp_path, dg_gcps):
    path, a = dg_gcps
    # The measured points are 2.5 columns right and 1.25 rows up of the RPC.
    shifted = tmp_path / "shifted.csv"
    lines = open(path).read().splitlines()
    with open(shifted, "w") as f:
        f.write(lines[0] + "\n")
        for line in lines[1:]:
            p = line.split(",")
            p[1] = repr(float(p[1]) + 2.5)
            p[2] = repr(float(p[2]) - 1.25)
            f.write(",".join(p) + "\n")
    want = cli_json("refine", DG_RPB, "--gcps", shifted, "--correction", "shift",
                    "-o", tmp_path / "cli.json", "-o", tmp_path / "cli.RPB", "--json")
    result = rfm.refine(rfm.read(DG_RPB), shifted, correction="shift",
                        outputs=[tmp_path / "py.json", tmp_path / "py.RPB"])
    corrected, report = result
    assert report == json.loads(json.dumps(want).replace("cli.", "py."))
    assert (tmp_path / "py.RPB").read_bytes() == (tmp_path / "cli.RPB").read_bytes()
    assert (tmp_path / "py.json").read_bytes() == (tmp_path / "cli.json").read_bytes()
    assert not corrected.is_plain_rpc00b and result.standard.is_plain_rpc00b
    col, row = corrected.project(a["lon"], a["lat"], a["h"])
    np.testing.assert_allclose(col, a["col"] + 2.5, atol=1e-6)
    np.testing.assert_allclose(row, a["row"] - 1.25, atol=1e-6)
    # From a path and from arrays: the same correction.
    arrays = dict(a, col=a["col"] + 2.5, row=a["row"] - 1.25)
    m2, r2 = rfm.refine(DG_RPB, arrays, correction="shift")
    np.testing.assert_allclose(m2.project(a["lon"], a["lat"], a["h"])[0], col, atol=1e-9)
    with pytest.raises(rfm.UsageError):
        rfm.refine(DG_RPB, arrays, correction="rotation")


def test_refine_refuses_points_outside_the_image(dg_gcps):
    _, a = dg_gcps
    far = dict(a, col=a["col"] + 1e5)
    with pytest.raises(rfm.InvalidContentError) as e:
        rfm.refine(DG_RPB, far)
    assert "outside" in str(e.value)


def ortho_args(tmp_path, name):
    return (str(ORTHO_DIR / "ortho_image.tif"), str(tmp_path / name))


def test_ortho_equals_rfm_ortho(tmp_path):
    dem = str(ORTHO_DIR / "ortho_dem.tif")
    img, out = ortho_args(tmp_path, "cli.tif")
    want = cli_json("ortho", img, out, "--dem", dem, "-r", "bilinear", "--json")
    seen = []
    img, out = ortho_args(tmp_path, "py.tif")
    got = rfm.ortho(img, out, dem=dem, r="bilinear", progress=lambda f, m: seen.append(f))
    assert without(got, "output") == without(want, "output")
    assert got["output"] == out
    assert seen and seen[-1] == pytest.approx(1.0, abs=1e-3)
    a = gdal.Open(out).ReadAsArray()
    b = gdal.Open(str(tmp_path / "cli.tif")).ReadAsArray()
    np.testing.assert_array_equal(a, b)
    with pytest.raises(rfm.IoError):
        rfm.ortho(img, out, dem=dem)
    rfm.ortho(img, out, height=450.0, overwrite=True, tr=(0.0001, 0.0001))
    assert gdal.Open(out).GetGeoTransform()[1] == pytest.approx(0.0001)
    # gdalwarp's -ts, -ot and -dstalpha by their names, as `rfm ortho` takes them.
    cli_out = str(tmp_path / "cli_ts.tif")
    want = cli_json("ortho", img, cli_out, "--height", "450", "-ts", "200", "100", "-ot",
                    "UInt16", "-dstalpha", "--json")
    got = rfm.ortho(img, tmp_path / "py_ts.tif", height=450.0, ts=(200, 100), ot="UInt16",
                    dstalpha=True)
    assert without(got, "output") == without(want, "output")
    ds = gdal.Open(str(tmp_path / "py_ts.tif"))
    assert (ds.RasterXSize, ds.RasterYSize, ds.RasterCount) == (200, 100, 2)
    assert ds.GetRasterBand(1).DataType == gdal.GDT_UInt16
    np.testing.assert_array_equal(ds.ReadAsArray(), gdal.Open(cli_out).ReadAsArray())


def test_ortho_with_a_model_and_cancel(tmp_path):
    img, out = ortho_args(tmp_path, "affine.tif")
    got = rfm.ortho(img, out, height=450.0, model=rfm.read(str(ORTHO_DIR / "ortho_affine.json")))
    assert got["width"] > 0
    img, out = ortho_args(tmp_path, "cancelled.tif")
    with pytest.raises(rfm.Error):
        rfm.ortho(img, out, height=450.0, progress=lambda f, m: f < 0.3)
    assert not (tmp_path / "cancelled.tif").exists()
    with pytest.raises(rfm.UsageError):
        rfm.ortho(img, out)


def test_batch_ortho_with_a_thread_pool(tmp_path):
    """The docs' concurrent.futures example: several scenes at once."""
    dem = str(ORTHO_DIR / "ortho_dem.tif")
    scenes = [str(ORTHO_DIR / "ortho_image.tif")] * 3

    def one(i_scene):
        i, scene = i_scene
        return rfm.ortho(scene, tmp_path / f"scene{i}.tif", dem=dem)

    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        reports = list(pool.map(one, enumerate(scenes)))
    assert len({(r["width"], r["height"]) for r in reports}) == 1
    first = gdal.Open(str(tmp_path / "scene0.tif")).ReadAsArray()
    for i in (1, 2):
        np.testing.assert_array_equal(gdal.Open(str(tmp_path / f"scene{i}.tif")).ReadAsArray(),
                                      first)
