#!/usr/bin/env bash
# The long SDPLIB problems, kept out of the default test run (scripts/test.sh): qpG11, maxG32
# and qpG51, 40-130 s each on one core.  Builds first (scripts/build.sh, set-up included); the
# data are read from ../shared/data/sdplib, and the tests skip with a message without them.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
CERTIGEO_SDPLIB_LONG=1 build/bin/certigeo_sdp_tests --gtest_filter='Large/SdplibLarge.*'
