#!/usr/bin/env bash
# Installs what rfm needs on Debian 12 (bookworm): compilers, CMake, GDAL 3.6,
# PROJ 9.1, Eigen 3.4, nlohmann-json, GoogleTest, clang for the fuzzers, the
# locale definitions a test compiles a decimal-comma locale from, QGIS's
# Python bindings for the QGIS rendering test (tests/qgis_render.py),
# pybind11, Python's headers, numpy and pytest for the Python module, Dask
# for the test of its Dask example.
set -euo pipefail
packages=(build-essential cmake ninja-build pkg-config git
          gdal-bin libgdal-dev libproj-dev proj-bin libeigen3-dev nlohmann-json3-dev
          libgtest-dev googletest clang libclang-rt-14-dev python3-gdal locales
          python3-qgis
          pybind11-dev
          python3-dev
          python3-numpy
          python3-pytest
          python3-dask
          python3-distributed)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
