#!/usr/bin/env bash
# Builds the Python module as a wheel with `pip install ./python` in a fresh
# venv (scikit-build-core and numpy from PyPI; GDAL, PROJ, Eigen,
# nlohmann-json and pybind11 from the system: scripts/install-deps.sh), then
# checks the installed package: it imports from the venv (not from the
# source tree), carries its native module and core library, and prints the
# numbers of `rfm eval` for the documented one-liner. Needs PyPI, so CI does
# not run it.
#   scripts/check-pip-install.sh [VENV_DIR] [RFM_CLI]
#   scripts/check-pip-install.sh --installed VENV_DIR [RFM_CLI]
# VENV_DIR (default: a new directory under /tmp) must not exist yet; RFM_CLI
# (default build/converter/rfm) gives the numbers to compare with.
# --installed only checks a venv into which `pip install ./python` has
# already installed rfm.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
installed=false
if [ "${1:-}" = --installed ]; then
  installed=true
  shift
  [ -x "${1:-}/bin/python" ] || { echo "check-pip-install: --installed needs a venv" >&2; exit 2; }
fi
venv=${1:-$(mktemp -u /tmp/rfm-pip-venv.XXXXXX)}
cli=${2:-$root/build/converter/rfm}
dg=$(cd "$root/.." && pwd)/shared/data/rpc/gdal_autotest/md_dg.RPB
[ -f "$dg" ] || dg=$root/samples/md_dg.RPB
if ! $installed; then
  if [ -e "$venv" ]; then
    echo "check-pip-install: $venv exists; give a new directory" >&2
    exit 2
  fi
  /usr/bin/python3 -m venv "$venv"
  start=$(date +%s)
  CMAKE_BUILD_PARALLEL_LEVEL=${CMAKE_BUILD_PARALLEL_LEVEL:-$(nproc)} \
    "$venv/bin/pip" install "$root/python"
  echo "check-pip-install: pip install took $(( $(date +%s) - start )) s"
fi

# From a directory without a package rfm in it, so that the import is the
# installed one.
cd "$(mktemp -d)"
"$venv/bin/python" - "$venv" <<'EOF'
import pathlib, sys
import rfm
where = pathlib.Path(rfm.__file__).resolve()
venv = pathlib.Path(sys.argv[1]).resolve()
assert venv in where.parents, f"rfm imported from {where}, not from the venv {venv}"
names = {p.name for p in where.parent.iterdir()}
assert any(n.startswith("_rfm.") for n in names) and "librfmcore.so.0" in names, names
print(f"check-pip-install: rfm {rfm.__version__} from {where.parent}")
EOF
got=$("$venv/bin/python" -c "import rfm; print(rfm.read('$dg').project(12.5798, 41.8791, 95))")
echo "check-pip-install: $got"
if [ -x "$cli" ]; then
  want=$(echo "12.5798 41.8791 95" | "$cli" eval "$dg" | awk '{print "(" $1 ", " $2 ")"}')
  if [ "$got" != "$want" ]; then
    echo "check-pip-install: rfm eval prints $want" >&2
    exit 1
  fi
  echo "check-pip-install: the same numbers as rfm eval"
else
  echo "check-pip-install: no $cli to compare with (build the CLI or pass RFM_CLI)"
fi
