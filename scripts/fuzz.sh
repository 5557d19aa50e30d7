#!/usr/bin/env bash
# Builds the libFuzzer harnesses (fuzz/) with clang + ASan/UBSan in build-fuzz/ and runs each for
# SECONDS_PER_TARGET seconds on a copy of its seed corpus (fuzz/corpus/<target>/).
# Usage: scripts/fuzz.sh [SECONDS_PER_TARGET=60]      (CI: scripts/fuzz.sh 20)
# Env:   FUZZ_TARGETS="fuzz_sdpa ..." to run a subset; FUZZ_JOBS (build parallelism, default nproc);
#        FUZZ_OUT (work dir, default build-fuzz/fuzz-run).
# Exit status: 0 if no harness crashed, 1 otherwise (the crash files are printed); 2 on setup error.
set -euo pipefail

SECONDS_PER_TARGET="${1:-60}"
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="$ROOT/build-fuzz"
OUT="${FUZZ_OUT:-$BUILD/fuzz-run}"
JOBS="${FUZZ_JOBS:-$(nproc)}"
ALL_TARGETS="fuzz_sdpa fuzz_similarity_json fuzz_problem_json fuzz_gps_csv fuzz_colmap_text fuzz_colmap_binary"
TARGETS="${FUZZ_TARGETS:-$ALL_TARGETS}"

if ! command -v clang++ >/dev/null 2>&1; then
  echo "fuzz.sh: clang++ not found, installing clang (apt-get)" >&2
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq clang
fi
# libFuzzer's runtime ships in libclang-rt-<ver>-dev on newer Debian; check that it links.
probe="$(mktemp -d)"
trap 'rm -rf "$probe"' EXIT
printf '#include <cstddef>\n#include <cstdint>\nextern "C" int LLVMFuzzerTestOneInput(const uint8_t*, size_t) { return 0; }\n' \
  > "$probe/p.cc"
if ! clang++ -fsanitize=fuzzer,address,undefined "$probe/p.cc" -o "$probe/p" 2>/dev/null; then
  ver="$(clang++ --version | sed -n 's/.*clang version \([0-9]*\).*/\1/p' | head -1)"
  echo "fuzz.sh: libFuzzer does not link; installing libclang-rt-${ver}-dev" >&2
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get install -y -qq "libclang-rt-${ver}-dev" || true
  clang++ -fsanitize=fuzzer,address,undefined "$probe/p.cc" -o "$probe/p" \
    || { echo "fuzz.sh: clang cannot link -fsanitize=fuzzer" >&2; exit 2; }
fi

CC=clang CXX=clang++ cmake -S "$ROOT" -B "$BUILD" -DCERTIGEO_FUZZ=ON -DCERTIGEO_BUILD_TESTS=OFF \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
# shellcheck disable=SC2086
cmake --build "$BUILD" -j "$JOBS" --target $TARGETS

max_len_for() {
  case "$1" in
    fuzz_similarity_json) echo 16384 ;;   # keeps parse + (<= 12 point) solve fast
    *) echo 65536 ;;
  esac
}

mkdir -p "$OUT"
failed=0
summary=""
for t in $TARGETS; do
  work="$OUT/$t"
  rm -rf "$work"
  mkdir -p "$work/corpus" "$work/artifacts"
  cp "$ROOT/fuzz/corpus/$t/"* "$work/corpus/" 2>/dev/null || true
  dict=()
  [ -f "$ROOT/fuzz/$t.dict" ] && dict=(-dict="$ROOT/fuzz/$t.dict")
  echo "=== $t: ${SECONDS_PER_TARGET}s" >&2
  set +e
  (cd "$work" && "$BUILD/fuzz/$t" "$work/corpus" "${dict[@]}" \
      -max_total_time="$SECONDS_PER_TARGET" -max_len="$(max_len_for "$t")" -timeout=30 \
      -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$work/artifacts/" \
      >"$work/log.txt" 2>&1)
  rc=$?
  set -e
  stats="$(grep -E '^#[0-9]+.*(DONE|pulse|NEW|REDUCE)' "$work/log.txt" | tail -1 | \
           sed -E 's/.*(cov: [0-9]+).*(exec\/s: [0-9]+).*/\1 \2/')"
  crashes="$(find "$work/artifacts" -type f 2>/dev/null)"
  if [ "$rc" -ne 0 ] || [ -n "$crashes" ]; then
    failed=1
    echo "!!! $t FAILED (exit $rc); log: $work/log.txt" >&2
    grep -E 'ERROR: |SUMMARY: |runtime error' "$work/log.txt" | head -5 >&2 || true
    for f in $crashes; do echo "crash file: $f" >&2; done
    summary+="$t: FAILED (exit $rc) $stats"$'\n'
  else
    summary+="$t: ok $stats"$'\n'
  fi
done
echo "--- fuzz summary (${SECONDS_PER_TARGET}s per target)" >&2
printf '%s' "$summary" >&2
exit "$failed"
