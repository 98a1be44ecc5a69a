"""The examples of docs/python.md run as documented."""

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
        # The CLI agrees file by file: exit 0 read, 3 not a model, 1 otherwise.
        code = cli("info", path, check=False).returncode
        assert code == {"converted": 0, "not-a-model": 3}.get(what, 1), (path, what)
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
