#!/usr/bin/env bash
# On-demand soak (not part of scripts/test.sh): generates a 5-minute synthetic sequence and
# repeats headless commands on it for SOAK_SECONDS (default 600), sampling each command's RSS
# from /proc every 0.2 s. Prints one row per run and fails when a command's peak RSS in a
# later round exceeds its first-round peak by more than SOAK_GROWTH_PCT percent (default 10)
# plus 32 MB, i.e. memory that grows with repetition instead of staying inside the caches'
# limits.
#
#   scripts/soak.sh [--gui] [build folder, default build]
#
# What the headless soak covers, honestly: each command is its own process, so this catches
# growth that depends on the input or on files the previous rounds wrote (the project,
# exports), not leaks that accumulate inside one long GUI session. The commands looped are
# info, sync, track, eval and export (export writes the labels, tracks, trajectories and
# report into a fresh folder each round); fit joins in when `--headless help` lists it.
#
# --gui runs the GUI soak instead (tests/soak/soak_gui.cpp, built here on demand): ONE main
# window under xvfb, on the same 5-minute sequence, repeating scrub / fit / accept / undo /
# redo / export rounds for SOAK_SECONDS with its resident memory sampled after every round;
# it fails when memory grows beyond the warm-up peak plus the caches' budgets, on any VTK
# error or warning, and, because it runs with LeakSanitizer preloaded, on any object (VTK's
# included) still allocated at exit (suppressions: tests/sanitizers/lsan_gui.supp, third-party
# libraries only).
set -euo pipefail
cd "$(dirname "$0")/.."
gui=0
if [ "${1:-}" = "--gui" ]; then gui=1; shift; fi
build="${1:-build}"
studio="$build/bin/sloper4d-studio"
[ -x "$studio" ] || { echo "soak: $studio not built (bash scripts/build.sh)" >&2; exit 1; }
duration="${SOAK_SECONDS:-600}"
growth_pct="${SOAK_GROWTH_PCT:-10}"
work="${SOAK_DIR:-$(mktemp -d /tmp/s4d-soak.XXXXXX)}"
seq="$work/seq_soak"
export QT_QPA_PLATFORM=offscreen

if [ ! -d "$seq" ]; then
  echo "soak: generating a ${SOAK_SEQUENCE_SECONDS:-300} s sequence in $seq"
  "$studio" --headless synth --out "$seq" --seconds "${SOAK_SEQUENCE_SECONDS:-300}" --seed 7 >/dev/null
fi
if [ "$gui" = 1 ]; then
  ninja -C "$build" soak_gui
  echo "soak: GUI rounds for ${duration} s (xvfb, LeakSanitizer preloaded)"
  QT_QPA_PLATFORM=xcb S4D_SOAK_SECONDS="$duration" xvfb-run -a -s "-screen 0 1600x1000x24" \
    env LD_PRELOAD="$(readlink -f "$(gcc -print-file-name=liblsan.so)") $(ls /usr/lib/*/dri/swrast_dri.so 2>/dev/null | head -n 1)" \
    LSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/lsan_gui.supp:print_suppressions=0" \
    "$build/bin/soak_gui" "$seq" "$work/gui"
  exit $?
fi
help=$("$studio" --headless help 2>&1 || true)
commands=(info sync track)
grep -qE '^\s*eval\b' <<<"$help" && commands+=(eval)
grep -qE '^\s*export\b' <<<"$help" && commands+=(export)
grep -qE '^\s*fit\b' <<<"$help" && commands+=(fit)
echo "soak: commands ${commands[*]} for ${duration} s"

args_for() {
  case "$1" in
    info) echo "info $seq --json" ;;
    sync) echo "sync $seq --auto --json" ;;
    track) echo "track $seq --json" ;;
    eval) echo "eval $seq --reference ground_truth --json" ;;
    export) rm -rf "$work/export"; echo "export $seq --out $work/export --what labels,tracks,trajectories,report" ;;
    fit) echo "fit $seq --segment 0:40" ;;
  esac
}

# Runs one command, prints its peak RSS in kB (sampled) and its exit code.
run_sampled() {
  local peak=0 rss
  # shellcheck disable=SC2086
  "$studio" --headless $1 >"$work/last.out" 2>&1 &
  local pid=$!
  while kill -0 "$pid" 2>/dev/null; do
    rss=$(awk '/^VmRSS:/ {print $2}' "/proc/$pid/status" 2>/dev/null || echo 0)
    [ -n "$rss" ] && [ "$rss" -gt "$peak" ] && peak=$rss
    sleep 0.2
  done
  local rc=0
  wait "$pid" || rc=$?
  echo "$peak $rc"
}

declare -A first_peak max_peak runs
start=$(date +%s)
round=0
failed=0
printf '%6s %-8s %8s %12s %5s\n' round command seconds peak_rss_mb exit
while [ $(( $(date +%s) - start )) -lt "$duration" ]; do
  round=$((round + 1))
  for c in "${commands[@]}"; do
    t0=$(date +%s.%N)
    read -r peak rc < <(run_sampled "$(args_for "$c")")
    t1=$(date +%s.%N)
    printf '%6d %-8s %8.1f %12.1f %5d\n' "$round" "$c" "$(echo "$t1 - $t0" | bc)" \
      "$(echo "$peak / 1024" | bc -l)" "$rc"
    if [ "$rc" -ne 0 ]; then
      echo "soak: $c failed (exit $rc):" >&2; tail -n 20 "$work/last.out" >&2; failed=1
    fi
    runs[$c]=$(( ${runs[$c]:-0} + 1 ))
    [ -z "${first_peak[$c]:-}" ] && first_peak[$c]=$peak
    [ "$peak" -gt "${max_peak[$c]:-0}" ] && max_peak[$c]=$peak
  done
done

echo
printf '%-8s %6s %14s %14s %10s\n' command runs first_peak_mb max_peak_mb bound_mb
for c in "${commands[@]}"; do
  bound=$(( first_peak[$c] * (100 + growth_pct) / 100 + 32 * 1024 ))
  printf '%-8s %6d %14.1f %14.1f %10.1f\n' "$c" "${runs[$c]}" "$(echo "${first_peak[$c]} / 1024" | bc -l)" \
    "$(echo "${max_peak[$c]} / 1024" | bc -l)" "$(echo "$bound / 1024" | bc -l)"
  if [ "${max_peak[$c]}" -gt "$bound" ]; then
    echo "soak: $c grew beyond its bound" >&2; failed=1
  fi
done
[ "$failed" -eq 0 ] && echo "soak: passed ($round rounds in $(( $(date +%s) - start )) s, work folder $work)"
exit "$failed"
