"""rfm.read, the GDAL metadata dicts, Model.write, Model.info and
Model.footprint against the CLI and GDAL, and the exception kinds."""

import json
import math
import os
import shutil

import numpy as np
import pytest
from osgeo import gdal

import rfm
from conftest import DG_RPB, ORTHO_DIR, SHARED, cli, cli_json, shared

gdal.UseExceptions()

READABLE = [
    "rpc/gdal_autotest/md_dg.RPB",
    "rpc/gdal_autotest/md_dg_2.XML",
    "rpc/gdal_autotest/RPC_md_ple.XML",
    "rpc/gdal_autotest/md_kompsat.rpc",
    "rpc/gdal_autotest/RPC-md_alos.txt",
    "rpc/gdal_autotest/byte_rpc.tif",
    "rpc/rpcm/rpc_IKONOS.txt",
    "rpc/rpcm/rpc_PLEIADES.xml",
]


@pytest.mark.parametrize("relative", READABLE)
def test_info_is_the_cli_json(relative):
    path = shared(relative)
    assert rfm.read(path).info() == cli_json("info", path, "--json")


def test_info_of_a_json_model_with_an_affine_correction():
    path = str(ORTHO_DIR / "ortho_affine.json")
    m = rfm.read(path)
    assert not m.is_plain_rpc00b
    assert m.info() == cli_json("info", path, "--json")


def test_properties(dg):
    info = dg.info()
    assert dg.order == 3
    assert dg.denominator == "separate"
    assert dg.source_path == DG_RPB
    assert dg.source_format == info["source"]["format"] == "RPB"
    assert dg.is_plain_rpc00b
    assert "md_dg.RPB" in repr(dg)
    assert "md_dg.RPB" in str(dg)


def test_gdal_metadata_round_trip_evaluates_like_gdal(dg):
    md = dg.to_gdal_metadata()
    assert md["LINE_OFF"] and len(md["LINE_NUM_COEFF"].split()) == 20
    # GDAL's own RPC transformer on the dict gives rfm's numbers.
    ds = gdal.GetDriverByName("MEM").Create("", 10, 10)
    ds.SetMetadata(md, "RPC")
    t = gdal.Transformer(ds, None, ["METHOD=RPC"])
    ok, (col, row, _) = t.TransformPoint(1, 12.5798, 41.8791, 95.0)
    got = dg.project(12.5798, 41.8791, 95.0)
    assert ok and abs(col - got[0]) < 1e-6 and abs(row - got[1]) < 1e-6
    # GetMetadata("RPC") of a dataset (values with GDAL's formatting) reads back.
    back = rfm.Model.from_gdal_metadata(ds.GetMetadata("RPC"))
    assert back.project(12.5798, 41.8791, 95.0) == pytest.approx(got, abs=1e-9)
    assert rfm.Model.from_gdal_metadata(md).to_gdal_metadata() == md


def test_gdal_metadata_of_a_tiff_with_rpc():
    path = shared("rpc/gdal_autotest/byte_rpc.tif")
    m = rfm.Model.from_gdal_metadata(gdal.Open(path).GetMetadata("RPC"))
    assert m.project(0.1, 0.2, 0.0) == pytest.approx(rfm.read(path).project(0.1, 0.2, 0.0),
                                                     abs=1e-9)


def test_from_gdal_metadata_names_the_missing_key(dg):
    md = dg.to_gdal_metadata()
    del md["LINE_SCALE"]
    with pytest.raises(rfm.InvalidContentError) as e:
        rfm.Model.from_gdal_metadata(md, name="scene 7")
    assert e.value.key.upper() == "LINE_SCALE"
    assert e.value.file == "scene 7"
    assert e.value.kind == "invalid-content"


def test_to_gdal_metadata_refuses_an_affine_corrected_model():
    m = rfm.read(str(ORTHO_DIR / "ortho_affine.json"))
    with pytest.raises(rfm.UnsupportedError):
        m.to_gdal_metadata()


@pytest.mark.parametrize("name", ["out.RPB", "out_RPC.TXT", "out.json"])
def test_write_is_byte_identical_to_convert(dg, tmp_path, name):
    dg.write(tmp_path / name)
    cli("convert", DG_RPB, tmp_path / ("cli_" + name))
    assert (tmp_path / name).read_bytes() == (tmp_path / ("cli_" + name)).read_bytes()
    back = rfm.read(tmp_path / name)
    assert back.to_gdal_metadata() == dg.to_gdal_metadata()


def test_write_refuses_to_replace_without_overwrite(dg, tmp_path):
    out = tmp_path / "m.RPB"
    out.write_text("keep me")
    with pytest.raises(rfm.IoError) as e:
        dg.write(out)
    assert isinstance(e.value, OSError)
    assert e.value.key == "overwrite"
    assert out.read_text() == "keep me"
    dg.write(out, overwrite=True)
    assert rfm.read(out).to_gdal_metadata() == dg.to_gdal_metadata()


def test_write_format_must_match_the_name(dg, tmp_path):
    dg.write(tmp_path / "a.RPB", format="RPB")
    with pytest.raises(rfm.UsageError):
        dg.write(tmp_path / "b.RPB", format="JSON")
    with pytest.raises(rfm.UnsupportedError):
        dg.write(tmp_path / "c.txt")


def test_error_kinds_tell_not_a_model_from_broken(tmp_path):
    with pytest.raises(rfm.NotAModelError) as e:
        rfm.read(shared("rpc/gdal_autotest/md_dg.IMD"))
    assert e.value.file.endswith("md_dg.IMD")
    broken = tmp_path / "broken.RPB"
    text = open(DG_RPB).read().replace("lineScale", "lineScal")
    broken.write_text(text)
    with pytest.raises(rfm.InvalidContentError) as e:
        rfm.read(broken)
    assert e.value.file == str(broken)
    assert "lineScale" in str(e.value)
    assert isinstance(e.value, rfm.Error) and isinstance(e.value, ValueError)
    with pytest.raises(rfm.IoError):
        rfm.read(tmp_path / "missing.RPB")
    assert rfm.InvalidInputError is rfm.InvalidContentError


def test_error_line_of_a_bad_number(tmp_path):
    lines = open(DG_RPB).read().splitlines(True)
    i = next(k for k, l in enumerate(lines) if l.strip().startswith("lineOffset"))
    lines[i] = "    lineOffset = abc;\n"
    bad = tmp_path / "bad.RPB"
    bad.write_text("".join(lines))
    with pytest.raises(rfm.InvalidContentError) as e:
        rfm.read(bad)
    cli_err = cli("info", bad, check=False)
    assert cli_err.returncode == 1
    assert e.value.line == i + 1
    assert str(e.value) in cli_err.stderr


def test_vsi_paths(tmp_path):
    import zipfile
    z = tmp_path / "m.zip"
    with zipfile.ZipFile(z, "w") as f:
        f.write(DG_RPB, "md_dg.RPB")
    m = rfm.read(f"/vsizip/{z}/md_dg.RPB")
    assert m.to_gdal_metadata() == rfm.read(DG_RPB).to_gdal_metadata()


@pytest.mark.parametrize("path", [DG_RPB, shared("rpc/gdal_autotest/byte_rpc.tif")])
def test_footprint_is_rfm_info_geojson(path):
    m = rfm.read(path)
    assert m.footprint() == cli_json("info", path, "--geojson")
    info = m.info()
    assert len(m.footprint(100.0)["features"]) == 1
    # At the domain's lowest height: the corners rfm info --json reports.
    low = m.footprint(info["footprint"]["low"]["height"])
    assert low["features"] == m.footprint()["features"][:1]


@pytest.mark.parametrize("path", [DG_RPB, str(ORTHO_DIR / "ortho_affine.json")])
def test_json_text_and_pickle_keep_the_model(path, tmp_path):
    import pickle
    m = rfm.read(path)
    m.write(tmp_path / "m.json")
    assert m.to_json() == (tmp_path / "m.json").read_text()
    back = rfm.Model.from_json(m.to_json())
    p = pickle.loads(pickle.dumps(m))
    assert (p.source_path, p.source_format) == (m.source_path, m.source_format)
    lon, lat, h = np.meshgrid(np.linspace(*m.ground_domain[0::3], 4),
                              np.linspace(*m.ground_domain[1::3], 4), 100.0)
    for other in (back, p):
        assert other.to_json() == m.to_json()
        np.testing.assert_array_equal(other.project(lon, lat, h)[0], m.project(lon, lat, h)[0])
    with pytest.raises(rfm.NotAModelError) as e:
        rfm.Model.from_json("{}", name="empty")
    assert e.value.file == "empty"


def test_a_process_pool_takes_models():
    import concurrent.futures
    import multiprocessing
    m = rfm.read(DG_RPB)
    ctx = multiprocessing.get_context("spawn")
    with concurrent.futures.ProcessPoolExecutor(1, mp_context=ctx) as pool:
        got = pool.submit(rfm.Model.project, m, 12.5798, 41.8791, 95.0).result()
    assert got == m.project(12.5798, 41.8791, 95.0)
