#!/usr/bin/env bash
# Exports (and, when a reference exists, evaluates) ONE sequence per call, so a scheduler can
# run a whole dataset in parallel. Output paths depend only on the sequence name, so a rerun
# replaces exactly the same files and a finished sequence is skipped.
#
#   scripts/batch_example.sh SEQ_DIR OUT_ROOT                 # one sequence
#   ls -d /data/sloper4d/seq* | parallel -j 4 scripts/batch_example.sh {} /data/out
#   SEQ_LIST=seqs.txt sbatch --array=1-$(wc -l < seqs.txt) scripts/batch_example.sh /data/out
#
# Environment: STUDIO (the executable, default build/bin/sloper4d-studio), WHAT (export
# parts, default all), REFERENCE (eval reference, default ground_truth when the sequence has
# one), EXTRA (more export options, e.g. "--model /models/smpl_male.npz").
# Exit code: the studio's (0 ok, 2 usage, 3 bad input, 1 internal error, 4 cancelled); one
# line "<seq> <code> <status>" is appended to OUT_ROOT/status.txt either way.
#SBATCH --job-name=sloper4d-export
#SBATCH --cpus-per-task=2
#SBATCH --mem=8G
#SBATCH --time=02:00:00
#SBATCH --output=logs/%x-%A_%a.out
set -uo pipefail

STUDIO=${STUDIO:-build/bin/sloper4d-studio}
WHAT=${WHAT:-all}
if [ -n "${SLURM_ARRAY_TASK_ID:-}" ]; then
  OUT_ROOT=${1:?usage: SEQ_LIST=FILE sbatch --array=1-N $0 OUT_ROOT}
  SEQ=$(sed -n "${SLURM_ARRAY_TASK_ID}p" "${SEQ_LIST:?set SEQ_LIST to a file of sequence folders}")
else
  SEQ=${1:?usage: $0 SEQ_DIR OUT_ROOT}
  OUT_ROOT=${2:?usage: $0 SEQ_DIR OUT_ROOT}
fi
name=$(basename "$SEQ")
out="$OUT_ROOT/$name"
mkdir -p "$OUT_ROOT"

status_of() {
  case $1 in
    0) echo ok ;; 2) echo usage ;; 3) echo bad_input ;; 4) echo cancelled ;; *) echo internal_error ;;
  esac
}
finish() {
  echo "$name $1 $(status_of "$1")" >> "$OUT_ROOT/status.txt"
  exit "$1"
}

# The report is written last: when it exists, the sequence is done.
if [ -f "$out/${name}_report.json" ]; then
  echo "$name: already exported, skipped"
  finish 0
fi

# --force: a half-finished earlier run of this same sequence may have left files (each one
# complete, since every file is written under a temporary name and renamed).
# shellcheck disable=SC2086
"$STUDIO" --headless export "$SEQ" --out "$out" --what "$WHAT" --force ${EXTRA:-}
rc=$?
[ "$rc" -ne 0 ] && finish "$rc"

ref=${REFERENCE:-}
if [ -z "$ref" ] && [ -f "$SEQ/ground_truth/smpl_gt.npz" ]; then ref=ground_truth; fi
if [ -n "$ref" ]; then
  "$STUDIO" --headless eval "$SEQ" --reference "$ref" --json > "$OUT_ROOT/$name.eval.json.tmp"
  rc=$?
  if [ "$rc" -eq 0 ]; then mv "$OUT_ROOT/$name.eval.json.tmp" "$OUT_ROOT/$name.eval.json"; else rm -f "$OUT_ROOT/$name.eval.json.tmp"; fi
fi
finish "$rc"
