#!/usr/bin/env bash
# Runs the whole chain on ONE sequence per call, so a scheduler can run a whole dataset in
# parallel: sync (jump peaks, clocks), track (2D track IDs), segment (the performer's LiDAR
# points), fit (the joint fit, accepting every segment that converged), export (labels with
# the fitted motion as opt_pose / opt_trans, tracks, trajectories, overlay video, report) and
# eval (when the sequence has a reference). Output paths depend only on the sequence name, so
# a rerun replaces exactly the same files and a finished sequence is skipped.
#
#   scripts/batch_example.sh SEQ_DIR OUT_ROOT                 # one sequence
#   ls -d /data/sloper4d/seq* | parallel -j 4 scripts/batch_example.sh {} /data/out
#   SEQ_LIST=seqs.txt sbatch --array=1-$(wc -l < seqs.txt) scripts/batch_example.sh /data/out
#
# Writes OUT_ROOT/<seq>/ (the export), OUT_ROOT/<seq>.work/ (the project <seq>.s4dproj and
# each step's JSON: the studio opens the project for the frames that need a human) and
# OUT_ROOT/<seq>.eval.json.
# Environment: STUDIO (the executable, default build/bin/sloper4d-studio), WHAT (export
# parts, default all), REFERENCE (eval reference, default ground_truth when the sequence has
# one), STEPS (default "sync track segment fit export eval"), FIT_EXTRA, EXPORT_EXTRA (more
# options, e.g. EXPORT_EXTRA="--model /models/smpl_male.npz").
# Exit code: the studio's (0 ok, 2 usage, 3 bad input, 1 internal error, 4 cancelled); one
# line "<seq> <code> <status> <step>" is appended to OUT_ROOT/status.txt either way.
#SBATCH --job-name=sloper4d-chain
#SBATCH --cpus-per-task=2
#SBATCH --mem=8G
#SBATCH --time=04:00:00
#SBATCH --output=logs/%x-%A_%a.out
set -uo pipefail

STUDIO=${STUDIO:-build/bin/sloper4d-studio}
WHAT=${WHAT:-all}
STEPS=${STEPS:-sync track segment fit export eval}
if [ -n "${SLURM_ARRAY_TASK_ID:-}" ]; then
  OUT_ROOT=${1:?usage: SEQ_LIST=FILE sbatch --array=1-N $0 OUT_ROOT}
  SEQ=$(sed -n "${SLURM_ARRAY_TASK_ID}p" "${SEQ_LIST:?set SEQ_LIST to a file of sequence folders}")
else
  SEQ=${1:?usage: $0 SEQ_DIR OUT_ROOT}
  OUT_ROOT=${2:?usage: $0 SEQ_DIR OUT_ROOT}
fi
name=$(basename "$SEQ")
out="$OUT_ROOT/$name"
work="$OUT_ROOT/$name.work"
project="$work/$name.s4dproj"
mkdir -p "$OUT_ROOT" "$work"

status_of() {
  case $1 in
    0) echo ok ;; 2) echo usage ;; 3) echo bad_input ;; 4) echo cancelled ;; *) echo internal_error ;;
  esac
}
finish() {  # finish CODE STEP
  echo "$name $1 $(status_of "$1") $2" >> "$OUT_ROOT/status.txt"
  exit "$1"
}
wants() { [[ " $STEPS " == *" $1 "* ]]; }
# step NAME JSON_FILE COMMAND...: runs one headless command, its JSON into the work folder
# (written under a temporary name, kept only when the step succeeded).
step() {
  local label=$1 json=$2; shift 2
  echo "== $name: $label"
  "$STUDIO" --headless "$@" > "$json.tmp"
  local rc=$?
  if [ "$rc" -ne 0 ]; then rm -f "$json.tmp"; finish "$rc" "$label"; fi
  mv "$json.tmp" "$json"
}

# The evaluation is written last: when it (or, without a reference, the report) exists, the
# sequence is done.
ref=${REFERENCE:-}
if [ -z "$ref" ] && [ -f "$SEQ/ground_truth/smpl_gt.npz" ]; then ref=ground_truth; fi
if [ -f "$OUT_ROOT/$name.eval.json" ] || { [ -z "$ref" ] && [ -f "$out/${name}_report.json" ]; }; then
  echo "$name: already done, skipped"
  finish 0 skipped
fi

# The jump peaks and clock models (an earlier run's project is replaced: the chain is rerun
# whole).
rm -f "$project" "$project"-*
wants sync && step sync "$work/sync.json" sync "$SEQ" --auto --project "$project" --json
wants track && step track "$work/track.json" track "$SEQ" --out "$work/${name}_tracks_mot.txt" --json
wants segment && step segment "$work/segment.json" \
  segment "$SEQ" --out "$work/${name}_human_points.json" --project "$project" --json
# shellcheck disable=SC2086
wants fit && step fit "$work/fit.json" fit "$SEQ" --project "$project" --accept --json ${FIT_EXTRA:-}
if wants export; then
  echo "== $name: export"
  # --force: a half-finished earlier run of this same sequence may have left files (each one
  # complete, since every file is written under a temporary name and renamed).
  # shellcheck disable=SC2086
  "$STUDIO" --headless export "$SEQ" --project "$project" --out "$out" --what "$WHAT" --force \
    ${EXPORT_EXTRA:-}
  rc=$?
  [ "$rc" -ne 0 ] && finish "$rc" export
fi
if wants eval && [ -n "$ref" ]; then
  step eval "$OUT_ROOT/$name.eval.json" eval "$SEQ" --project "$project" --reference "$ref" --json
fi
finish 0 done
