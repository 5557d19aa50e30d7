#!/usr/bin/env bash
# The main job on bundled data: build, then solve an SDPLIB problem and print its certificate.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
problem=${1:-data/sdplib/theta1.dat-s}
echo "== certigeo sdp $problem"
build/bin/certigeo sdp "$problem"
