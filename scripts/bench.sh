#!/usr/bin/env bash
# Builds and runs every benchmark (tests/bench/bench_*.cpp), printing their figures.
# On demand only: timings are never assertions in the test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh benchmarks  # not in the default build (tests/bench/CMakeLists.txt)
# glibc's allocator makes llvmpipe and large-buffer timings swing 2-3x; fix its thresholds.
export GLIBC_TUNABLES=glibc.malloc.mmap_threshold=67108864:glibc.malloc.trim_threshold=268435456
for b in build/bin/bench_*; do
  [ -x "$b" ] || continue
  echo "=== $(basename "$b")"
  "$b" "$@"
done
