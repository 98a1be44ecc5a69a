"""Shared helpers of the Python module's tests: where the data and the rfm
binary are (ctest sets RFM_SHARED_DATA, RFM_SOURCE_DIR and RFM_CLI; run by
hand, they default to the layout of a clone with build/ inside it)."""

import json
import os
import pathlib
import subprocess

import pytest

HERE = pathlib.Path(__file__).resolve().parent
SOURCE = pathlib.Path(os.environ.get("RFM_SOURCE_DIR", HERE.parents[1]))
SHARED = pathlib.Path(os.environ.get("RFM_SHARED_DATA", SOURCE.parent / "shared" / "data"))
CLI = os.environ.get("RFM_CLI", str(SOURCE / "build" / "converter" / "rfm"))

DG_RPB = str(SHARED / "rpc" / "gdal_autotest" / "md_dg.RPB")
ORTHO_DIR = SOURCE / "samples" / "ortho"


def shared(relative: str) -> str:
    return str(SHARED / relative)


def sample(relative: str) -> str:
    return str(SOURCE / "samples" / relative)


def cli(*args: str, stdin: str = "", check: bool = True) -> subprocess.CompletedProcess:
    """Runs the rfm command; fails the test on a non-zero exit when `check`."""
    p = subprocess.run([CLI, *map(str, args)], input=stdin, capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"rfm {' '.join(map(str, args))} exited {p.returncode}: {p.stderr}")
    return p


def cli_json(*args: str, stdin: str = ""):
    return json.loads(cli(*args, stdin=stdin).stdout)


def cli_eval(model: str, lines, *options: str):
    """`rfm eval` on points: one list of floats (or None for 'failed') per line."""
    out = cli("eval", model, *options, stdin="".join(" ".join(map(repr, p)) + "\n" for p in lines))
    rows = []
    for line in out.stdout.splitlines():
        rows.append(None if line.startswith("failed") else [float(t) for t in line.split()])
    return rows


@pytest.fixture
def dg():
    import rfm
    return rfm.read(DG_RPB)
