#!/usr/bin/env bash
# Configures (once) and builds the Release tree in build/. Extra arguments go to ninja.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ ! -f build/build.ninja ]; then
  cmake --preset release -DS4D_BUILD_TESTS=ON >/tmp/sloper4d-configure.log 2>&1 || {
    cat /tmp/sloper4d-configure.log >&2; exit 1; }
fi
# Two compile jobs fit the machines' 2 cores; the heavy VTK/PCL units need ~1.5 GB each.
ninja -C build -j "${S4D_JOBS:-2}" "$@"
