#!/usr/bin/env bash
# Sets everything up (Debian packages, build) and runs the whole test suite with ctest.
# Exits non-zero on any failure. Benchmarks are not run here: see scripts/bench.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
bash scripts/setup.sh
bash scripts/build.sh
echo "test: build done after $(( $(date +%s) - start )) s"
cd build
ctest --output-on-failure -j "${S4D_TEST_JOBS:-2}" --timeout 900
echo "test: all tests passed in $(( $(date +%s) - start )) s (setup and build included)"
