#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz, clang + ASan + UBSan) in build-fuzz and runs each
# for a bounded time:   scripts/fuzz.sh [seconds per target, default 30] [target ...]
# A long on-demand run is the same with a bigger number (scripts/fuzz.sh 3600 fuzz_pickle).
# Seeds are read from tests/fuzz/corpus/<parser>/ (never written); what a run discovers goes
# to build-fuzz/fuzz-corpus/<parser>/ and is reused by the next run. A crash, a leak, an
# uncaught exception other than FormatError, a timeout or an allocation over the limit stops
# that target; its input is saved as build-fuzz/fuzz-artifacts/<target>-crash-<sha1> and the
# script fails at the end, listing them. Turn each one into a regression unit test.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-30}"
shift || true
build="${S4D_FUZZ_BUILD:-build-fuzz}"
if [ ! -f "$build/build.ninja" ]; then
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O0 -gline-tables-only" \
    "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O0 -gline-tables-only" \
    -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang -DS4D_BUILD_FUZZ=ON \
    -DS4D_BUILD_GUI=OFF -DS4D_BUILD_BENCH=OFF >/tmp/sloper4d-fuzz-configure.log 2>&1 || {
    cat /tmp/sloper4d-fuzz-configure.log >&2; exit 1; }
fi
ninja -C "$build" -j "${S4D_JOBS:-2}" fuzz_all s4d_crash_session

targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for src in tests/fuzz/fuzz_*.cpp; do targets+=("$(basename "$src" .cpp)"); done
fi

# A current-schema project as a seed: the crash test's editing script, 12 steps.
mkdir -p "$build/fuzz-corpus/project" "$build/fuzz-artifacts"
if [ ! -f "$build/fuzz-corpus/project/current.s4dproj" ]; then
  tmp=$(mktemp -d)
  ASAN_OPTIONS=detect_leaks=0 "$build/bin/s4d_crash_session" "$tmp/p.s4dproj" "$tmp/export" 0 12 >/dev/null
  /usr/bin/python3 -c "import sqlite3,sys; d=sqlite3.connect(sys.argv[1]); d.execute('PRAGMA wal_checkpoint(TRUNCATE)'); d.execute('VACUUM'); d.close()" "$tmp/p.s4dproj"
  cp "$tmp/p.s4dproj" "$build/fuzz-corpus/project/current.s4dproj"
  rm -rf "$tmp"
fi

export ASAN_OPTIONS="${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1:allocator_may_return_null=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}"
failed=()
for t in "${targets[@]}"; do
  parser="${t#fuzz_}"
  mkdir -p "$build/fuzz-corpus/$parser"
  echo "=== $t: ${seconds} s"
  # -malloc_limit_mb: a header that makes a parser allocate more than this is a finding
  # (limits::checkAllocation must refuse it first). -timeout: one input may take 10 s.
  if ! "$build/bin/$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2560 \
      -malloc_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$build/fuzz-artifacts/$t-" \
      "$build/fuzz-corpus/$parser" "tests/fuzz/corpus/$parser" >"$build/fuzz-artifacts/$t.log" 2>&1; then
    failed+=("$t")
    tail -n 60 "$build/fuzz-artifacts/$t.log"
  fi
  grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb|^#[0-9]+.*DONE" \
    "$build/fuzz-artifacts/$t.log" | tr '\n' ' ' || true
  echo
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: FAILED: ${failed[*]} (inputs in $build/fuzz-artifacts/)" >&2
  ls -1 "$build/fuzz-artifacts/" | grep -E -- "-(crash|leak|timeout|oom)-" >&2 || true
  exit 1
fi
echo "fuzz: ${#targets[@]} targets ran ${seconds} s each without a finding"
