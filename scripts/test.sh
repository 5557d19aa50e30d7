#!/usr/bin/env bash
# Builds everything and runs the whole test suite (CTest): the C++ tests, the installed-package
# test and the Python package's pytest suite (incl. Ray on a local instance).
set -euo pipefail
cd "$(dirname "$0")/.."
# A venv with numpy, pytest, pybind11 and ray (last line printed: its python); the extension
# itself is built in build/ with everything else, so no library is compiled twice.
PY="$(bash scripts/setup_python.sh --deps-only | tail -n 1)"
bash scripts/build.sh -DCERTIGEO_PYTHON=ON -DCERTIGEO_PYTHON_EXECUTABLE="$PY"
cd build
ctest --output-on-failure -j"$(nproc)" --timeout 1500
