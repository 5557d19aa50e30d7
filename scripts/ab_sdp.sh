#!/usr/bin/env bash
# A/B timing of the SDP solver: the sdp/ sources at a git ref (A, default HEAD) against the
# working tree (B), both loaded into one process and alternated on the same problem
# (bench/ab/).  On this project's 2-core VMs the speed of the host drifts by up to 1.7x within
# minutes, so two separate runs of `certigeo bench sdp` cannot show a change of a few percent;
# rounds of a few hundred solves taken in turn can.  Prints, per problem, the median time of
# each build, the median and spread of the per-round ratio B / A, and whether both builds took
# the same iterations to the same objective.
#
# Usage: scripts/ab_sdp.sh [REF] [PROBLEM ...]
#   REF       git ref for build A (default HEAD)
#   PROBLEM   rand22 rand22d rand88 orbsoc50 orblmi50 trivial1x1 (default: rand22 rand22d orbsoc50)
# Env: AB_ROUNDS (default 40), AB_TURN_S (seconds per turn, default 0.05),
#      AB_BUILD (default build-ab), AB_JOBS (compile jobs, default 2).
# Needs the build dependencies only (scripts/setup.sh); compiles with the Release flags of
# CMakeLists.txt.  Not part of CI.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
REF="${1:-HEAD}"
[ $# -gt 0 ] && shift
PROBLEMS=("$@")
[ ${#PROBLEMS[@]} -eq 0 ] && PROBLEMS=(rand22 rand22d orbsoc50)
BUILD="${AB_BUILD:-$ROOT/build-ab}"
JOBS="${AB_JOBS:-2}"
CXX="${CXX:-g++}"
FLAGS=(-O3 -DNDEBUG -fPIC -fvisibility=hidden -std=c++20 -isystem /usr/include/eigen3)
mkdir -p "$BUILD"

# Builds one shared library from the sdp/ and bench/ sources under $1 (and the working tree's
# entry point, which needs only sdp::Solve and the generators) into $2.
build_lib() {
  local src="$1" out="$2" obj="$2.obj" pids=() f
  rm -rf "$obj" && mkdir -p "$obj"
  for f in "$src"/sdp/*.cc "$src/bench/sdp_generators.cc" "$ROOT/bench/ab/ab_entry.cc"; do
    "$CXX" "${FLAGS[@]}" -I"$src" -c "$f" -o "$obj/$(basename "$f" .cc).o" &
    pids+=($!)
    if [ ${#pids[@]} -ge "$JOBS" ]; then
      wait "${pids[0]}"
      pids=("${pids[@]:1}")
    fi
  done
  for f in "${pids[@]}"; do wait "$f"; done
  "$CXX" -shared -Wl,-Bsymbolic -o "$out" "$obj"/*.o -llapack -lblas -pthread
  rm -rf "$obj"
}

sha="$(git -C "$ROOT" rev-parse --verify "$REF^{commit}")"
lib_a="$BUILD/sdp-${sha:0:12}.so"
if [ ! -s "$lib_a" ]; then
  echo "ab: building A = $REF (${sha:0:12})"
  tree="$BUILD/src-${sha:0:12}"
  rm -rf "$tree" && mkdir -p "$tree"
  git -C "$ROOT" archive "$sha" sdp bench | tar -x -C "$tree"
  build_lib "$tree" "$lib_a"
  rm -rf "$tree"
fi
# B is rebuilt when the working tree's sources change.
wsum="$(cat "$ROOT"/sdp/*.h "$ROOT"/sdp/*.cc "$ROOT"/bench/sdp_generators.* "$ROOT"/bench/ab/ab_entry.cc |
        sha1sum | cut -c1-12)"
lib_b="$BUILD/sdp-worktree-$wsum.so"
if [ ! -s "$lib_b" ]; then
  echo "ab: building B = working tree"
  build_lib "$ROOT" "$lib_b"
fi
"$CXX" -O2 -std=c++17 -o "$BUILD/ab" "$ROOT/bench/ab/ab_main.cc" -ldl

echo "A = $REF (${sha:0:12}), B = working tree"
for p in "${PROBLEMS[@]}"; do
  "$BUILD/ab" "$lib_a" "$lib_b" "$p" "${AB_ROUNDS:-40}" "${AB_TURN_S:-0.05}"
done
