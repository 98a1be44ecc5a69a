"""The examples of docs/python.md run as documented."""

import json
import pathlib
import subprocess
import sys

import pytest

import rfm
from conftest import CLI, SHARED, SOURCE, cli

sys.path.insert(0, str(SOURCE / "python" / "examples"))
from convert_folder import convert_folder  # noqa: E402


def test_folder_conversion_on_the_shared_data(tmp_path):
    src = SHARED / "rpc"
    outcome = convert_folder(src, tmp_path)
    assert len(outcome) == sum(1 for p in src.rglob("*") if p.is_file())
    converted = [p for p, what in outcome.items() if what == "converted"]
    assert len(converted) >= 20
    for path, what in outcome.items():
        # The CLI agrees file by file: `rfm info --json` reads it, or fails
        # with the error kind the script skipped it by.
        p = cli("info", "--json", path, check=False)
        if what == "converted":
            assert p.returncode == 0, (path, p.stderr)
        else:
            assert p.returncode != 0, path
            error = json.loads(p.stderr.strip().splitlines()[-1])["error"]  # --json: on stderr
            assert error["kind"] == what, (path, p.stderr)
    # Every converted file reads back as the model it came from.
    import numpy as np
    for path in converted:
        m = rfm.read(path)
        rel = path.relative_to(src)
        suffix = ".RPB" if m.is_plain_rpc00b else ".json"
        back = rfm.read(tmp_path / rel.parent / (rel.name.replace(".", "_") + suffix))
        d = m.ground_domain
        lon, lat, h = np.meshgrid(np.linspace(d[0], d[3], 5), np.linspace(d[1], d[4], 5),
                                  np.linspace(d[2], d[5], 3))
        c0, r0 = m.project(lon, lat, h)
        c1, r1 = back.project(lon, lat, h)
        np.testing.assert_allclose(c1, c0, rtol=0, atol=1e-9, err_msg=str(path))
        np.testing.assert_allclose(r1, r0, rtol=0, atol=1e-9, err_msg=str(path))
    # A converted file is what `rfm convert` writes.
    dg = src / "gdal_autotest" / "md_dg.RPB"
    cli("convert", dg, tmp_path / "cli.RPB")
    assert (tmp_path / "gdal_autotest" / "md_dg_RPB.RPB").read_bytes() == \
        (tmp_path / "cli.RPB").read_bytes()


def test_the_must_show_command_prints_the_numbers_of_rfm_eval():
    dg = SHARED / "rpc" / "gdal_autotest" / "md_dg.RPB"
    code = f"import rfm; print(rfm.read({str(dg)!r}).project(12.5798, 41.8791, 95))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    want = cli("eval", dg, stdin="12.5798 41.8791 95\n").stdout.split()
    assert out.strip() == f"({want[0]}, {want[1]})"


def docs_python_block(containing: str) -> str:
    """The ```python block of docs/python.md that contains `containing`."""
    text = (SOURCE / "docs" / "python.md").read_text()
    blocks = [b.split("```", 1)[0] for b in text.split("```python\n")[1:]]
    found = [b for b in blocks if containing in b]
    assert len(found) == 1, f"docs/python.md: {len(found)} python blocks contain {containing!r}"
    return found[0]


def test_the_docs_folder_conversion_is_the_tested_example():
    def function(text):
        body = text[text.index("def convert_folder"):]
        body = body[:body.index("    return outcome") + len("    return outcome")]
        return [line for line in body.splitlines() if line.strip() and '"""' not in line]

    doc = docs_python_block("def convert_folder")
    example = (SOURCE / "python" / "examples" / "convert_folder.py").read_text()
    assert function(doc) == function(example)


def test_the_docs_dask_example_on_a_local_cluster(tmp_path):
    """The Dask example of docs/python.md as written, with a local in-process
    cluster for the scheduler's address and the samples for /shared."""
    pytest.importorskip("distributed", reason="scripts/install-deps.sh installs python3-distributed")
    code = docs_python_block("dask.distributed")
    address = 'Client("scheduler:8786")'
    assert address in code and "/shared/" in code
    ortho = SOURCE / "samples" / "ortho"
    (tmp_path / "ortho").mkdir()
    code = code.replace(address, "Client(processes=False, n_workers=1, threads_per_worker=2,"
                                 " dashboard_address=None)")
    code = code.replace("/shared/dem.tif", str(ortho / "ortho_dem.tif"))
    code = code.replace("/shared/ortho/", f"{tmp_path}/ortho/")
    scenes = [tmp_path / f"scene{i}.tif" for i in range(3)]
    for s in scenes:  # the sample scene and its .RPB under three names
        s.symlink_to(ortho / "ortho_image.tif")
        s.with_suffix(".RPB").symlink_to(ortho / "ortho_image.RPB")
    printed = []
    namespace = {"scenes": scenes, "print": lambda *a: printed.append(a)}
    try:
        exec(compile(code, "docs/python.md (Dask example)", "exec"), namespace)
    finally:
        if "client" in namespace:
            namespace["client"].close()
    assert len(printed) == len(scenes)
    want = rfm.ortho(str(scenes[0]), tmp_path / "direct.tif", dem=str(ortho / "ortho_dem.tif"))
    from osgeo import gdal
    direct = gdal.Open(str(tmp_path / "direct.tif")).ReadAsArray()
    for s, (output, width, height) in zip(scenes, printed):
        assert output == f"{tmp_path}/ortho/{s.stem}.tif"
        assert (width, height) == (want["width"], want["height"])
        assert (gdal.Open(output).ReadAsArray() == direct).all()
