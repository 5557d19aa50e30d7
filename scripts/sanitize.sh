#!/usr/bin/env bash
# Builds the whole project and test suite with AddressSanitizer + UBSan (CERTIGEO_SANITIZE=ON,
# RelWithDebInfo) in build-asan/ and runs CTest. Any ASan report (overflow, use-after-free, leak)
# or UBSan report stops the test process with an error, so the run is clean only if ctest passes.
# Usage: scripts/sanitize.sh [extra ctest args...]
# Env:   SANITIZE_JOBS (build and ctest parallelism, default 2), SANITIZE_BUILD (default
#        build-asan), SANITIZE_EXCLUDE (ctest -E regex; default certigeo_downstream; set it empty
#        to run that too).
# Exit status: ctest's (0 = clean).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${SANITIZE_BUILD:-$ROOT/build-asan}"
JOBS="${SANITIZE_JOBS:-2}"
# certigeo_downstream builds a separate, unsanitized project against the install tree.
EXCLUDE="${SANITIZE_EXCLUDE-certigeo_downstream}"

# halt_on_error: the first finding fails the test; detect_leaks: LeakSanitizer at exit.
export ASAN_OPTIONS="${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1:abort_on_error=0:strict_string_checks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

cmake -S "$ROOT" -B "$BUILD" -DCERTIGEO_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$BUILD" -j "$JOBS"

args=(--output-on-failure -j "$JOBS" --timeout 1800)
[ -n "$EXCLUDE" ] && args+=(-E "$EXCLUDE")
cd "$BUILD"
start=$(date +%s)
set +e
ctest "${args[@]}" "$@"
rc=$?
set -e
echo "sanitize.sh: ctest exit $rc after $(( $(date +%s) - start )) s (ASan+UBSan, $BUILD)" >&2
exit "$rc"
