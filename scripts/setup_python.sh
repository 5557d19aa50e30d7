#!/usr/bin/env bash
# Sets up the Python side of certigeo: a virtual environment with the build and test
# dependencies (scikit-build-core, pybind11, numpy, pytest, ray), then `pip install .` into it.
# Idempotent and fast when nothing changed (a stamp records the last install).
#
#   bash scripts/setup_python.sh             # venv at build/python-venv
#   CERTIGEO_VENV=/path/to/venv bash scripts/setup_python.sh
#   PYTHON=/usr/bin/python3.11 bash scripts/setup_python.sh
#   bash scripts/setup_python.sh --deps-only  # the venv and dependencies, no `pip install .`
#                                             # (CTest builds the extension in build/ instead)
#
# Prints the venv's python as its last line, for CMake: -DCERTIGEO_PYTHON_EXECUTABLE=...
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT="$(pwd)"

VENV="${CERTIGEO_VENV:-$ROOT/build/python-venv}"
PYTHON="${PYTHON:-python3}"
# ray[client] adds what `--address ray://host:10001` needs (grpcio) to the core package.
DEPS=(scikit-build-core pybind11 numpy pytest "ray[client]")

DEPS_ONLY=0
for arg in "$@"; do
  case "$arg" in
    --deps-only) DEPS_ONLY=1 ;;
    *) echo "usage: $0 [--deps-only]" >&2; exit 2 ;;
  esac
done

log() { echo "setup_python: $*" >&2; }

# 1. A python with venv, pip and headers (Debian: python3-venv, python3-pip, python3-dev).
if ! command -v "$PYTHON" >/dev/null 2>&1 ||
   ! "$PYTHON" -c 'import venv, ensurepip, sysconfig, os, sys; \
       sys.exit(0 if os.path.exists(os.path.join(sysconfig.get_paths()["include"], "Python.h")) else 1)' \
       2>/dev/null; then
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  log "installing python3-venv python3-pip python3-dev with apt-get"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends \
    python3 python3-venv python3-pip python3-dev
  if ! command -v "$PYTHON" >/dev/null 2>&1; then PYTHON=/usr/bin/python3; fi
fi

# 2. The venv and its dependencies (skipped when they import).
if [ ! -x "$VENV/bin/python" ]; then
  log "creating $VENV"
  "$PYTHON" -m venv "$VENV"
fi
VPY="$VENV/bin/python"
if ! "$VPY" -c 'import importlib.util as u, sys
sys.exit(any(u.find_spec(m) is None for m in
             ("scikit_build_core", "pybind11", "numpy", "pytest", "ray", "grpc")))' 2>/dev/null; then
  log "installing ${DEPS[*]}"
  "$VPY" -m pip install -q --upgrade pip
  "$VPY" -m pip install -q "${DEPS[@]}"
fi

if [ "$DEPS_ONLY" -eq 1 ]; then
  echo "$VPY"
  exit 0
fi

# 3. `pip install .` when a source file is newer than the last install.  No build isolation
# (the venv has the build dependencies) and a persistent build dir (pyproject.toml), so a
# reinstall only recompiles what changed.
STAMP="$VENV/.certigeo-installed"
newer=""
if [ -f "$STAMP" ] && "$VPY" -c 'import certigeo' 2>/dev/null; then
  newer="$(find pyproject.toml CMakeLists.txt cmake api sdp bnb io problems python \
             -newer "$STAMP" -type f \( -name '*.cc' -o -name '*.h' -o -name '*.py' \
             -o -name '*.txt' -o -name '*.cmake' -o -name '*.toml' \) -print -quit 2>/dev/null)"
else
  newer="(not installed)"
fi
if [ -n "$newer" ]; then
  log "pip install . (changed: $newer)"
  touch "$STAMP.new"
  CMAKE_BUILD_PARALLEL_LEVEL="${CMAKE_BUILD_PARALLEL_LEVEL:-2}" \
    "$VPY" -m pip install -q --no-build-isolation "$ROOT"
  mv "$STAMP.new" "$STAMP"
else
  log "certigeo is up to date in $VENV"
fi
"$VPY" -c 'import certigeo' >/dev/null
echo "$VPY"
