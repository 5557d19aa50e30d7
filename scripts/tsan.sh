#!/usr/bin/env bash
# Builds the SDP test binary with ThreadSanitizer in build-tsan/ and runs the tests that use the
# solver's thread team (sdp/thread_team.h): the team itself, the split Schur assembly and
# Cholesky factor, split dgemm products, and whole solves on two threads.  Any data race report
# fails the run.  Not part of CI (a few minutes on 2 cores).
# Usage: scripts/tsan.sh [gtest filter]     (default: the thread-team tests)
# Env:   TSAN_JOBS (build parallelism, default 2), TSAN_BUILD (default build-tsan).
# OpenBLAS runs single-threaded as in the solver (OPENBLAS_NUM_THREADS=1): its own worker pool
# synchronizes in uninstrumented code, which TSan would report as races inside libopenblas.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${TSAN_BUILD:-$ROOT/build-tsan}"
JOBS="${TSAN_JOBS:-2}"
FILTER="${1:-ThreadTeam*:SchurCholesky*:SchurAssembly*:Solver.ThreadTeam*}"

cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS="-fsanitize=thread" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread" >/dev/null
# gtest_discover_tests runs the binary at build time; fine under TSan once it links.
cmake --build "$BUILD" -j "$JOBS" --target certigeo_sdp_tests
export OPENBLAS_NUM_THREADS=1
export TSAN_OPTIONS="${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1}"
"$BUILD/bin/certigeo_sdp_tests" --gtest_filter="$FILTER"
