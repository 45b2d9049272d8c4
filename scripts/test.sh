#!/usr/bin/env bash
# The README test command. Stages, each with a banner; the script fails as soon as one fails:
#   1. setup      Debian packages (scripts/setup.sh)
#   2. build      the Release tree in build/ (scripts/build.sh)
#   3. tests      ctest in build/ (every test; the GUI tests with the LeakSanitizer preload)
#   4. fuzz       every libFuzzer target (ASan + UBSan) for S4D_FUZZ_SECONDS (default 5) each;
#                 longer runs on demand: scripts/fuzz.sh 300
# One more stage runs as CI's separate step after this command (.ci/run), so that this command
# stays within its 40-minute budget on 2 cores:
#      sanitize   AddressSanitizer + UBSan (clang, -O2 -g1) in build-asan/: the whole core test
#                 suite (every test but the GUI's), about 41 minutes on 2 cores;
#                 S4D_ASAN_SUBSET=1 runs only the tests of every parser, of the project store and
#                 the SIGKILL test; S4D_ASAN_GUI=1 adds the GUI tests (16 more minutes).
#                 Run it here with S4D_STAGES="sanitize".
# S4D_STAGES="build tests" picks the stages (default "setup build tests fuzz");
# S4D_SKIP_STAGES="fuzz" skips some (for a quick local run).
# Benchmarks are not run here: see scripts/bench.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
jobs="${S4D_TEST_JOBS:-2}"

# Errors are fatal and reported with a stack: a sanitizer finding fails its test.
export ASAN_OPTIONS="${ASAN_OPTIONS:-halt_on_error=1:abort_on_error=1:detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$PWD/tests/sanitizers/lsan.supp:print_suppressions=0}"

stage_setup() { bash scripts/setup.sh; }
stage_build() { bash scripts/build.sh; }
stage_tests() {
  (cd build && ctest --output-on-failure -j "$jobs" --timeout 900)
}
# Inside run_stage's `if !`, bash ignores set -e, so every step below says `|| return 1`.
stage_sanitize() {
  # clang: its sanitized compile is about a sixth cheaper than gcc's. A tree configured with
  # another compiler cannot be switched in place, so it is rebuilt.
  if [ -f build-asan/CMakeCache.txt ] && ! grep -q '^CMAKE_CXX_COMPILER:.*clang++' build-asan/CMakeCache.txt; then
    rm -rf build-asan
  fi
  # S4D_ASAN_GUI=1 adds the widgets, the studio and the GUI tests (on demand: another 16
  # minutes, more than CI's 90 leave beside the test command). The .deb test is not run there.
  local gui=OFF exclude=no-asan
  if [ "${S4D_ASAN_GUI:-0}" = 1 ]; then gui=ON exclude="no-asan|packaging"; fi
  # Configured every time (a no-op when nothing changed) so that a changed flag reaches an
  # existing build-asan. -O2 keeps the generator-heavy tests affordable; asserts stay on; -g1
  # (line tables) is all a sanitizer stack needs. The tests' own code is not instrumented
  # (S4D_SANITIZE_TEST_CODE=OFF, tests/CMakeLists.txt): each call into the core still is.
  cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang \
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O2 -g1" \
    -DS4D_SANITIZE=ON -DS4D_SANITIZE_TEST_CODE=OFF -DS4D_BUILD_GUI="$gui" -DS4D_BUILD_BENCH=OFF \
    >/tmp/sloper4d-asan-configure.log 2>&1 || { cat /tmp/sloper4d-asan-configure.log >&2; return 1; }
  # Label no-asan: for a test that measures time or speed (ASan makes code 2-5x slower),
  # set where the label is set, with the reason. No test carries it today.
  if [ "${S4D_ASAN_SUBSET:-0}" != 1 ]; then
    ninja -C build-asan -j "${S4D_JOBS:-2}" || return 1
    # The longest tests start first (ctest orders by cost): the costs of an earlier run.
    mkdir -p build-asan/Testing/Temporary
    [ -f build-asan/Testing/Temporary/CTestCostData.txt ] ||
      cp tests/sanitizers/asan_test_cost.txt build-asan/Testing/Temporary/CTestCostData.txt
    (cd build-asan && ctest --output-on-failure -j "${S4D_ASAN_TEST_JOBS:-3}" --timeout 1800 -LE "$exclude")
    return
  fi
  local modules="pointcloud pickle npz formats labels project"
  local targets="s4d_crash_session test_reliability" m
  for m in $modules; do targets="$targets test_$m"; done
  ninja -C build-asan -j "${S4D_JOBS:-2}" $targets || return 1
  # Each module's gtest binary runs all of its tests (ctest labels carry no module name).
  for m in $modules; do
    echo "--- asan: test_$m"
    (cd build-asan && "bin/test_$m" --gtest_brief=1) || return 1
  done
  (cd build-asan && ctest --output-on-failure -j "$jobs" --timeout 1800 -L reliability)
}
stage_fuzz() { bash scripts/fuzz.sh "${S4D_FUZZ_SECONDS:-5}"; }

run_stage() {
  local name=$1
  if [[ " ${S4D_SKIP_STAGES:-} " == *" $name "* ]]; then
    echo "=== test: stage '$name' skipped (S4D_SKIP_STAGES)"
    return 0
  fi
  local t0
  t0=$(date +%s)
  echo "================================================================"
  echo "=== test: stage '$name'"
  echo "================================================================"
  if ! "stage_$name"; then
    echo "=== test: stage '$name' FAILED after $(( $(date +%s) - t0 )) s" >&2
    exit 1
  fi
  echo "=== test: stage '$name' passed in $(( $(date +%s) - t0 )) s ($(( $(date +%s) - start )) s total)"
}

for stage in ${S4D_STAGES:-setup build tests fuzz}; do run_stage "$stage"; done
echo "test: all stages passed in $(( $(date +%s) - start )) s (setup and builds included)"
