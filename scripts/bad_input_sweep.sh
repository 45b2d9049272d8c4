#!/usr/bin/env bash
# Adversarial bad-input sweep of the headless commands.
#
# usage: scripts/bad_input_sweep.sh [BIN] [WORKDIR]
#   BIN      the studio binary (default build/bin/sloper4d-studio, relative to the current
#            folder or else to the repository this script lives in)
#   WORKDIR  where everything is written (default: a new mktemp folder); it must be new,
#            empty, or a folder an earlier run of this script made (it is then cleared)
#
# BIN is copied into WORKDIR/tools first and the copy is run, so a build relinking BIN meanwhile
# cannot change (or briefly remove) the binary under test.
#
# Generates one light capture (synth, 6 s, seed 3, 32 beams x 256 columns, 320x180 video),
# then for each case hard-link copies it (cp -al: nothing is copied, and every damaged file
# is first removed, never changed in place, so the base capture stays intact; this is
# checked at the end), damages one input, and runs the headless commands that read it,
# each under `timeout` (S4D_SWEEP_TIMEOUT, default 60 s).
#
# Each run is classified:
#   OK-named    exit 3 and stderr mentions the damaged entry's basename (for a LiDAR frame
#               also its folder lidar_frames_rot; some cases name the output or sequence folder)
#   OK-usage    exit 2 where the case is a command-line problem
#   CLEAN       exit 0 (acceptable only where the case says the input is tolerated: a gap,
#               NaN points that are dropped, a partial video, a frame `info` does not parse ...;
#               for `info`, which summarises and lists problems, when a line of its output names
#               the damaged entry as a problem)
#   UNNAMED     exit 3 without naming the damaged entry
#   WRONG-CODE  exit 1, or exit 2 for bad data, or any other code below 124
#   CRASH       killed by a signal (exit >= 128, not the timeout)
#   HANG        timed out
# and gets a verdict: ok (OK-named, OK-usage, acceptable CLEAN), review (UNNAMED, CLEAN where
# the input should have been refused), FAIL (WRONG-CODE, CRASH, HANG).
#
# Prints one line per run: CASE COMMAND EXIT CLASS VERDICT first-line-of-stderr (the first
# "error:" line when there is one, else the first line), writes the same to WORKDIR/sweep.tsv
# (with the expectation and the seconds taken), and at the end the totals per class, the
# cases and runs, and every run whose verdict is not ok. Exits 1 if any CRASH, HANG or
# WRONG-CODE occurred (or the base capture changed), 0 otherwise, 2 on its own usage errors.
#
# Needs bash >= 5, coreutils (timeout, cp -al, mkfifo) and /usr/bin/python3 with numpy (the
# pickle, npz, PCD and SQLite cases; they are skipped and listed without it). Writes nothing
# outside WORKDIR.

set -u
export LC_ALL=C

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/.." && pwd)

BIN=${1:-build/bin/sloper4d-studio}
if [[ ! -x "$BIN" && "$BIN" != /* && -x "$repo/$BIN" ]]; then BIN="$repo/$BIN"; fi
if [[ ! -x "$BIN" ]]; then
  echo "bad_input_sweep: $BIN is not an executable (usage: $0 [BIN] [WORKDIR])" >&2
  exit 2
fi
BIN=$(cd "$(dirname "$BIN")" && pwd)/$(basename "$BIN")
BIN_GIVEN=$BIN

if [[ $# -ge 2 ]]; then
  WORK=$2
  if [[ -e "$WORK" && ! -d "$WORK" ]]; then
    echo "bad_input_sweep: WORKDIR $WORK exists and is not a folder" >&2
    exit 2
  fi
  mkdir -p -- "$WORK" || exit 2
  WORK=$(cd "$WORK" && pwd)
  if [[ -n "$(ls -A "$WORK")" ]]; then
    if [[ -f "$WORK/.bad-input-sweep" ]]; then
      # An earlier sweep: remove its FIFOs first (nothing may block), then its files.
      find "$WORK" -type p -delete 2>/dev/null
      rm -rf -- "$WORK/base" "$WORK/cases" "$WORK/tools" "$WORK/sweep.tsv"
    else
      echo "bad_input_sweep: WORKDIR $WORK is not empty and not an earlier sweep's folder" >&2
      exit 2
    fi
  fi
else
  WORK=$(mktemp -d "${TMPDIR:-/tmp}/s4d-bad-input.XXXXXX") || exit 2
fi
touch "$WORK/.bad-input-sweep"

TIMEOUT=${S4D_SWEEP_TIMEOUT:-60}
PY=/usr/bin/python3
HAVE_PY=0
if [[ -x "$PY" ]] && "$PY" -c 'import numpy, pickle, sqlite3, json' 2>/dev/null; then HAVE_PY=1; fi

BASE="$WORK/base"
TOOLS="$WORK/tools"
TSV="$WORK/sweep.tsv"
SEQNAME=seq001_synth
FR=lidar_data/lidar_frames_rot
TRAJ=lidar_data/lidar_trajectory.txt
LAB=${SEQNAME}_labels.pkl
DP=dataset_params.json
MP4=rgb_data/$SEQNAME.MP4
BVH=mocap_data/${SEQNAME}_second.bvh
IMU=mocap_data/${SEQNAME}_second.npz
PLY=lidar_data/${SEQNAME}_120frames.ply
HPGT=ground_truth/human_points.json
HPSEQ=${SEQNAME}_human_points.json
COCO=${SEQNAME}_detections_coco.json
MOT=${SEQNAME}_tracks_mot.txt
GT=ground_truth/smpl_gt.npz
PROJ=$SEQNAME.s4dproj

# Nothing may be left blocking: every FIFO this script made goes when it ends.
cleanup_fifos() { [[ -d "$WORK/cases" ]] && find "$WORK/cases" -type p -delete 2>/dev/null; true; }
trap cleanup_fifos EXIT
trap 'cleanup_fifos; exit 130' INT TERM

mkdir -p "$TOOLS" "$WORK/cases"

# The sweep runs a snapshot of the binary: a build relinking BIN meanwhile must not change the
# binary under test (or make it briefly unreadable) halfway through.
snapshot_ok=0
for attempt in 1 2 3 4 5 6 7 8 9 10; do
  if cp -- "$BIN_GIVEN" "$TOOLS/sloper4d-studio" 2>/dev/null && chmod +x "$TOOLS/sloper4d-studio" &&
    timeout 60 "$TOOLS/sloper4d-studio" --headless help </dev/null >/dev/null 2>&1; then
    snapshot_ok=1
    break
  fi
  echo "bad_input_sweep: $BIN_GIVEN not usable yet (attempt $attempt), waiting 30 s" >&2
  sleep 30
done
if [[ $snapshot_ok != 1 ]]; then
  echo "bad_input_sweep: could not take a working copy of $BIN_GIVEN" >&2
  exit 1
fi
BIN="$TOOLS/sloper4d-studio"
echo "== binary: $BIN_GIVEN ($(stat -c '%s bytes, modified %y' "$BIN_GIVEN"), md5 $(md5sum <"$BIN" | cut -d' ' -f1)), run as $BIN"
printf 'case\tcommand\texit\tclass\tverdict\texpect\tseconds\tstderr\n' >"$TSV"

declare -A COUNT=()
CASES=0
RUNS=0
SKIPPED=()
NOTOK=()
NOTES=()
CASE=""
CDIR=""
SEQ=""
OUT=""
T=""
NAMES=()
ULIMIT_F=""
CASE_CLEAN=0

# ---------------------------------------------------------------------------------------------
# The Python side: every damage that needs pickle, numpy, sqlite3 or byte surgery.
cat >"$TOOLS/damage.py" <<'PY'
import json, os, pickle, random, shutil, sqlite3, struct, sys
import numpy as np

nan = float("nan")
inf = float("inf")
op = sys.argv[1]
a = sys.argv[2:]

def write(path, data):
    with open(path, "wb") as f:
        f.write(data)

def pcd_split(src):
    raw = open(src, "rb").read()
    pos = 0
    header = []
    while True:
        end = raw.index(b"\n", pos)
        line = raw[pos:end].decode("ascii")
        header.append(line)
        pos = end + 1
        if line.startswith("DATA"):
            break
    return header, raw[pos:]

def pcd_dtype(header):
    h = {l.split()[0]: l.split()[1:] for l in header if l and not l.startswith("#")}
    kinds = {("F", "4"): "<f4", ("F", "8"): "<f8", ("U", "1"): "u1", ("U", "2"): "<u2",
             ("U", "4"): "<u4", ("I", "1"): "i1", ("I", "2"): "<i2", ("I", "4"): "<i4"}
    return np.dtype([(n, kinds[(t, s)]) for n, t, s in zip(h["FIELDS"], h["TYPE"], h["SIZE"])])

if op == "garbage":                      # DST N SEED: N seeded random bytes
    dst, n, seed = a[0], int(a[1]), int(a[2])
    write(dst, random.Random(seed).randbytes(n))
elif op == "pickle_edit":                # SRC DST CODE: d = the pickle; CODE edits d
    d = pickle.load(open(a[0], "rb"))
    exec(a[2])
    write(a[1], pickle.dumps(d, protocol=2))
elif op == "pickle_obj":                 # DST CODE: CODE sets obj
    g = {"np": np, "nan": nan}
    exec(a[1], g)
    write(a[0], pickle.dumps(g["obj"], protocol=2))
elif op == "deep_pickle":                # DST DEPTH: lists nested DEPTH deep (raw opcodes)
    depth = int(a[1])
    write(a[0], b"\x80\x02" + b"]" * depth + b"a" * (depth - 1) + b".")
elif op == "npz_edit":                   # SRC DST CODE: d = dict of the arrays
    z = np.load(a[0])
    d = {k: z[k] for k in z.files}
    exec(a[2])
    with open(a[1], "wb") as f:
        np.savez(f, **d)
elif op == "json_edit":                  # SRC DST CODE: d = the JSON value
    d = json.load(open(a[0]))
    exec(a[2])
    open(a[1], "w").write(json.dumps(d))
elif op == "text_edit":                  # SRC DST CODE: lines = the lines, without newline
    lines = open(a[0]).read().split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    exec(a[2])
    open(a[1], "w").write("".join(l + "\n" for l in lines))
elif op == "pcd_header":                 # SRC DST CODE: h = header lines (DATA last)
    h, body = pcd_split(a[0])
    exec(a[2])
    write(a[1], ("\n".join(h) + "\n").encode("ascii") + body)
elif op == "pcd_data":                   # SRC DST CODE: p = structured array of the points
    h, body = pcd_split(a[0])
    p = np.frombuffer(body, dtype=pcd_dtype(h)).copy()
    exec(a[2])
    hh = [l for l in h]
    for i, l in enumerate(hh):
        if l.startswith("WIDTH"): hh[i] = "WIDTH %d" % len(p)
        if l.startswith("POINTS"): hh[i] = "POINTS %d" % len(p)
    write(a[1], ("\n".join(hh) + "\n").encode("ascii") + p.tobytes())
elif op == "pcd_ascii":                  # SRC DST CODE: rows = ascii lines of the points
    h, body = pcd_split(a[0])
    p = np.frombuffer(body, dtype=pcd_dtype(h))
    rows = [" ".join(str(v) for v in r) for r in p.tolist()]
    exec(a[2])
    hh = h[:-1] + ["DATA ascii"]
    write(a[1], ("\n".join(hh) + "\n" + "\n".join(rows) + "\n").encode("ascii"))
elif op == "pcd_lzf":                    # SRC DST: binary_compressed header, corrupt stream
    h, body = pcd_split(a[0])
    h[-1] = "DATA binary_compressed"
    junk = random.Random(7).randbytes(4000)
    write(a[1], ("\n".join(h) + "\n").encode("ascii")
          + struct.pack("<II", len(junk), len(body)) + junk)
elif op == "sqlite_foreign":             # DST: an SQLite database that is no project
    db = sqlite3.connect(a[0])
    db.execute("CREATE TABLE customers(id INTEGER PRIMARY KEY, name TEXT)")
    db.execute("INSERT INTO customers(name) VALUES ('not a project')")
    db.commit()
    db.close()
elif op == "sqlite_exec":                # SRC DST SQL: a copy of SRC with SQL run on it
    shutil.copyfile(a[0], a[1])
    db = sqlite3.connect(a[1])
    db.executescript(a[2])
    db.commit()
    db.close()
else:
    sys.exit("damage.py: unknown operation " + op)
PY

dmg() { "$PY" "$TOOLS/damage.py" "$@"; }

# ---------------------------------------------------------------------------------------------
# Cases and runs.

# A case whose damage needs something this machine lacks is listed, not run.
skip_case() { SKIPPED+=("$1: $2"); }

# begin NAME [REL]: a fresh hard-link copy of the base as CDIR/seq001_synth; T = SEQ/REL, the
# entry to damage (removed first, so the base's file is never touched); NAMES = what a good
# message names.
begin() {
  end_case
  CASE=$1
  CASES=$((CASES + 1))
  CDIR="$WORK/cases/$CASE"
  SEQ="$CDIR/$SEQNAME"
  OUT="$CDIR/out"
  mkdir -p "$CDIR" "$OUT"
  cp -al "$BASE" "$SEQ"
  NAMES=()
  T=""
  CASE_CLEAN=0
  if [[ $# -ge 2 && -n "$2" ]]; then
    T="$SEQ/$2"
    rm -rf -- "$T"
    NAMES=("$(basename "$T")")
    [[ "$(basename "$(dirname "$T")")" == lidar_frames_rot ]] && NAMES+=("lidar_frames_rot")
  fi
}

# end_case: FIFOs of the finished case go, so nothing later can block on them.
end_case() {
  if [[ -n "$CDIR" && -d "$CDIR" ]]; then find "$CDIR" -type p -delete 2>/dev/null; fi
  ULIMIT_F=""
  true
}

names() { NAMES=("$@"); }

mentions() {  # mentions FILE...: does one of the files name one of NAMES?
  local n f
  for n in "${NAMES[@]}"; do
    [[ -z "$n" ]] && continue
    for f in "$@"; do grep -qF -- "$n" "$f" 2>/dev/null && return 0; done
  done
  return 1
}

mentions_problem() {  # mentions_problem FILE...: a line naming one of NAMES as a problem
  local n f
  for n in "${NAMES[@]}"; do
    [[ -z "$n" ]] && continue
    for f in "$@"; do
      grep -F -- "$n" "$f" 2>/dev/null |
        grep -qiE 'problem|missing|warning|error|gap|match|not |refus|fifo|director|invalid|empty' && return 0
    done
  done
  return 1
}

# run [-t|-r|-u] COMMAND ARGS...: one headless run on the current case.
#   (default) bad input: exit 3 naming the damaged entry is expected
#   -t  tolerated: exit 0 is acceptable too
#   -r  info-like report: exit 0 is acceptable when a line of stdout or stderr names the
#       damaged entry as a problem (missing, gap, not ..., FIFO, ...)
#   -u  command-line problem: exit 2 is expected
run() {
  local expect=bad
  case "$1" in
    -t) expect=tolerated; shift ;;
    -r) expect=report; shift ;;
    -u) expect=usage; shift ;;
  esac
  local cmd=$1
  shift
  RUNS=$((RUNS + 1))
  local stem="$CDIR/run$RUNS.$cmd"
  local t0=$EPOCHREALTIME
  (
    if [[ -n "$ULIMIT_F" ]]; then
      ulimit -f "$ULIMIT_F"
      trap '' XFSZ
    fi
    exec timeout -k 5 "$TIMEOUT" "$BIN" --headless "$cmd" "$@"
  ) </dev/null >"$stem.out" 2>"$stem.err"
  local rc=$?
  local t1=$EPOCHREALTIME
  local secs
  secs=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }')
  local class
  if [[ $rc -eq 124 ]] || { [[ $rc -eq 137 ]] && awk -v s="$secs" -v t="$TIMEOUT" 'BEGIN { exit !(s >= t) }'; }; then
    class=HANG
  elif [[ $rc -ge 128 ]]; then
    class=CRASH
  elif [[ $rc -eq 0 ]]; then
    class=CLEAN
    CASE_CLEAN=$((CASE_CLEAN + 1))
  elif [[ $rc -eq 3 ]]; then
    if mentions "$stem.err"; then class=OK-named; else class=UNNAMED; fi
  elif [[ $rc -eq 2 && $expect == usage ]]; then
    class=OK-usage
  else
    class=WRONG-CODE
  fi
  local verdict
  case "$class" in
    OK-named | OK-usage) verdict=ok ;;
    CLEAN)
      if [[ $expect == tolerated ]]; then verdict=ok
      elif [[ $expect == report ]] && mentions_problem "$stem.out" "$stem.err"; then verdict=ok
      else verdict=review
      fi ;;
    UNNAMED) verdict=review ;;
    *) verdict=FAIL ;;
  esac
  local line
  line=$(grep -m1 '^error' "$stem.err" 2>/dev/null || true)
  [[ -z "$line" ]] && line=$(grep -m1 -v '^[[:space:]]*$' "$stem.err" 2>/dev/null || true)
  [[ $class == CRASH ]] && line="[signal $((rc - 128))] $line"
  [[ $class == HANG ]] && line="[timeout ${TIMEOUT}s] $line"
  line=${line//$'\t'/ }
  line=${line:0:300}
  COUNT[$class]=$((${COUNT[$class]:-0} + 1))
  printf '%-28s %-12s %3s %-10s %-6s %s\n' "$CASE" "$cmd" "$rc" "$class" "$verdict" "$line"
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$CASE" "$cmd" "$rc" "$class" "$verdict" "$expect" \
    "$secs" "$line" >>"$TSV"
  if [[ $verdict != ok ]]; then
    NOTOK+=("$CASE | $cmd | exit $rc | $class ($verdict, expected $expect) | $line")
  fi
}

note() { NOTES+=("$CASE: $*"); echo "note: $CASE: $*"; }

# Run sets per input.
pcd_runs() {  # pcd_runs INFOFLAG [FLAG]: the commands that read LiDAR frames (FLAG: the others')
  local f=${2:-}
  run "$1" info "$SEQ"
  run $f segment "$SEQ" --out "$OUT/hp.json"
  run $f map "$SEQ" --out "$OUT/map.pcd"
  run $f trajcheck "$SEQ" --stride 10
  run $f make-labels "$SEQ" --out "$OUT/labels.pkl"
}
pcd_content_runs() {  # the frame itself is damaged: also register it alone
  pcd_runs -t
  run register "$T" "$SEQ/$FR/$F21" --voxel 0.5
}
traj_runs() {
  run -r info "$SEQ"
  run segment "$SEQ" --out "$OUT/hp.json"
  run map "$SEQ" --out "$OUT/map.pcd"
  run trajcheck "$SEQ" --stride 10
  run export "$SEQ" --out "$OUT/export" --what trajectories,report
}
traj_runs_tolerated() {
  run -t info "$SEQ"
  run -t segment "$SEQ" --out "$OUT/hp.json"
  run -t map "$SEQ" --out "$OUT/map.pcd"
  run -t trajcheck "$SEQ" --stride 10
  run -t export "$SEQ" --out "$OUT/export" --what trajectories,report
}
labels_runs() {
  run -r info "$SEQ"
  run segment "$SEQ" --out "$OUT/hp.json"
  run fit "$SEQ" --segment 0:39 --preset fast
  run eval "$SEQ" --reference ground_truth
  run sync "$SEQ"
  run export "$SEQ" --out "$OUT/export" --what labels,report
}
dp_runs() {
  run -r info "$SEQ"
  run export "$SEQ" --out "$OUT/export" --what labels,report
  run export "$SEQ" --out "$OUT/export_video" --what video --video-frames 5
}
mp4_runs() {
  local f=${1:-}
  run ${f:--r} info "$SEQ"
  run $f detect "$SEQ" --stride 30 --out "$OUT/det.txt"
  run $f export "$SEQ" --out "$OUT/export" --what video --video-frames 10
}
bvh_runs() {
  run -r info "$SEQ"
  run bvh2smpl "$T" --out "$OUT/motion.npz"
}
ply_runs() {
  run -r info "$SEQ"
  run fit "$SEQ" --segment 0:39 --preset fast
  run register "$T" "$SEQ/$FR/$F21" --voxel 0.5
}
hpgt_runs() {
  run segment "$SEQ" --out "$OUT/hp.json"
}
hpseq_runs() {
  run make-labels "$SEQ" --out "$OUT/labels.pkl"
  run export "$SEQ" --out "$OUT/export" --what labels
}
coco_runs() {
  run -r info "$SEQ"
  run track "$SEQ"
  run sync "$SEQ"
  run export "$SEQ" --out "$OUT/export" --what tracks
}
mot_runs() {
  run -r info "$SEQ"
  run track "$SEQ" --source mot
  run mot-eval "$T" "$BASE/$MOT"
}
gt_runs() {
  run eval "$SEQ" --reference ground_truth
  run fit "$SEQ" --segment 0:39 --preset fast
  run export "$SEQ" --out "$OUT/export" --what report --reference ground_truth
}
imu_runs() {
  run -r info "$SEQ"
  run sync "$SEQ"
  run make-labels "$SEQ" --out "$OUT/labels.pkl"
}
proj_runs() {  # the damaged project is the sequence's own (SEQ/seq001_synth.s4dproj)
  run fits "$SEQ" --project "$T"
  run eval "$SEQ" --reference ground_truth --project "$T"
  run segment "$SEQ" --out "$OUT/hp.json"
  run export "$SEQ" --out "$OUT/export" --what labels,report --project "$T"
  run fits "$SEQ" --project "$T" --accept all
}
proj_check_unchanged() {  # proj_check_unchanged SUM SIZE: a refused project must stay byte-identical
  local now
  now=$(md5sum <"$T" | cut -d' ' -f1)
  if [[ "$now" != "$1" ]]; then
    if [[ $CASE_CLEAN -eq 0 ]]; then
      note "every run refused the project, yet its bytes changed ($2 -> $(stat -c %s "$T") bytes)"
    else
      note "the project was accepted by $CASE_CLEAN run(s) and its bytes changed ($2 -> $(stat -c %s "$T") bytes)"
    fi
  fi
}

# ---------------------------------------------------------------------------------------------
echo "== generating the base capture in $BASE"
if ! timeout 300 "$BIN" --headless synth --out "$BASE" --seconds 6 --seed 3 --lidar-beams 32 \
    --lidar-columns 256 --video 320x180 </dev/null >"$WORK/synth.log" 2>&1; then
  echo "bad_input_sweep: synth failed, see $WORK/synth.log" >&2
  cat "$WORK/synth.log" >&2
  exit 1
fi
for f in "$TRAJ" "$LAB" "$DP" "$MP4" "$BVH" "$IMU" "$PLY" "$HPGT" "$COCO" "$MOT" "$GT"; do
  [[ -f "$BASE/$f" ]] || { echo "bad_input_sweep: the base capture lacks $f" >&2; exit 1; }
done
mapfile -t FRAMES < <(ls "$BASE/$FR" | sort)
F20=${FRAMES[20]}
F21=${FRAMES[21]}
F30=${FRAMES[30]}
BASE_SUM=$(cd "$BASE" && find . -type f -print0 | sort -z | xargs -0 md5sum | md5sum | cut -d' ' -f1)

# Reference inputs made once from a pristine copy: a real project and a segmentation.
mkdir -p "$TOOLS/src"
cp -al "$BASE" "$TOOLS/src/$SEQNAME"
HAVE_PROJ=0
if timeout 120 "$BIN" --headless fit "$TOOLS/src/$SEQNAME" --segment 0:39 --preset fast \
    --project "$TOOLS/real.s4dproj" </dev/null >"$TOOLS/proj.log" 2>&1 && [[ -s "$TOOLS/real.s4dproj" ]]; then
  HAVE_PROJ=1
fi
HAVE_HPSEQ=0
if timeout 120 "$BIN" --headless segment "$TOOLS/src/$SEQNAME" --out "$TOOLS/hp_seq.json" \
    </dev/null >"$TOOLS/hp.log" 2>&1 && [[ -s "$TOOLS/hp_seq.json" ]]; then
  HAVE_HPSEQ=1
fi
rm -rf -- "$TOOLS/src"

needpy() {  # needpy NAME: 0 when Python with numpy is there, else the case is skipped
  [[ $HAVE_PY == 1 ]] && return 0
  skip_case "$1" "needs $PY with numpy"
  return 1
}

echo "== sweep (timeout ${TIMEOUT}s per run)"

# --- PCD frames ------------------------------------------------------------------------------
# A lost frame (or a folder in its place) is a gap: tolerated, reported.
begin pcd_deleted "$FR/$F20"
pcd_runs -t -t
begin pcd_folder "$FR/$F20"; mkdir "$T"
pcd_runs -t -t
begin pcd_fifo "$FR/$F20"; mkfifo "$T"
pcd_runs -r
run register "$T" "$SEQ/$FR/$F21" --voxel 0.5
begin pcd_dangling_symlink "$FR/$F20"; ln -s "$CDIR/nowhere.pcd" "$T"
pcd_runs -r
begin pcd_truncated_data "$FR/$F20"; head -c 3000 "$BASE/$FR/$F20" >"$T"
pcd_content_runs
begin pcd_empty "$FR/$F20"; : >"$T"
pcd_content_runs
if needpy pcd_garbage; then
  begin pcd_garbage "$FR/$F20"; dmg garbage "$T" 100000 1
  pcd_content_runs
fi
pcd_header_case() {  # pcd_header_case NAME PYTHON: the 20th frame's header edited by PYTHON (on h)
  needpy "$1" || return 0
  begin "$1" "$FR/$F20"
  dmg pcd_header "$BASE/$FR/$F20" "$T" "$2"
  pcd_content_runs
}
pcd_header_case pcd_points_billions '
for i, l in enumerate(h):
    if l.startswith("POINTS"): h[i] = "POINTS 4000000000"
    if l.startswith("WIDTH"): h[i] = "WIDTH 4000000000"'
pcd_header_case pcd_size_lie '
for i, l in enumerate(h):
    if l.startswith("SIZE"): h[i] = "SIZE 4 4 4 4 4 8"'
pcd_header_case pcd_fields_short '
for i, l in enumerate(h):
    if l.startswith("FIELDS"): h[i] = "FIELDS x y z"'
if needpy pcd_lzf_corrupt; then
  begin pcd_lzf_corrupt "$FR/$F20"; dmg pcd_lzf "$BASE/$FR/$F20" "$T"
  pcd_content_runs
fi
if needpy pcd_ascii_not_number; then
  begin pcd_ascii_not_number "$FR/$F20"
  dmg pcd_ascii "$BASE/$FR/$F20" "$T" 'rows[40] = "1.0 abc 2.0 0 1 0"'
  pcd_content_runs
fi
if needpy pcd_nan_points; then
  # NaN coordinates in 200 points: dropped (and counted) or kept, never a failure.
  begin pcd_nan_points "$FR/$F20"
  dmg pcd_data "$BASE/$FR/$F20" "$T" 'p["x"][:200] = np.nan; p["z"][200:210] = np.inf'
  pcd_runs -t -t
  run -t register "$T" "$SEQ/$FR/$F21" --voxel 0.5
fi
begin pcd_extra_frame "$FR/1000000000_000.pcd"; cp "$BASE/$FR/$F30" "$T"
run export "$SEQ" --out "$OUT/export" --what labels,report
pcd_runs -r
begin pcd_duplicate_time "$FR/${F30%.pcd}0.pcd"; cp "$BASE/$FR/$F30" "$T"
run export "$SEQ" --out "$OUT/export" --what labels,report
pcd_runs -r
begin pcd_folder_empty "$FR"; mkdir "$T"
pcd_runs -r
begin pcd_folder_is_file "$FR"; printf 'not a folder\n' >"$T"
pcd_runs -r

# --- lidar_trajectory.txt -------------------------------------------------------------------
begin traj_missing "$TRAJ"; names "$(basename "$T")" "$SEQ/lidar_data" "trajectory: missing"
traj_runs
begin traj_fifo "$TRAJ"; mkfifo "$T"
traj_runs
begin traj_empty "$TRAJ"; : >"$T"
traj_runs
begin traj_truncated_line "$TRAJ"; head -c $(($(stat -c %s "$BASE/$TRAJ") - 30)) "$BASE/$TRAJ" >"$T"
traj_runs
begin traj_nan "$TRAJ"; awk 'NR == 50 { $2 = "nan" } { print }' "$BASE/$TRAJ" >"$T"
traj_runs
begin traj_not_number "$TRAJ"; awk 'NR == 50 { $3 = "1.2.3" } { print }' "$BASE/$TRAJ" >"$T"
traj_runs
begin traj_too_few_columns "$TRAJ"; awk 'NR == 30 { $5 = "" } { print }' "$BASE/$TRAJ" >"$T"
traj_runs
begin traj_zero_quaternion "$TRAJ"; awk 'NR == 60 { $5 = "0.0"; $6 = "0.0"; $7 = "0.0"; $8 = "0.0" } { print }' "$BASE/$TRAJ" >"$T"
traj_runs
# The last 10 PCDs have no pose: a message about those frames names their folder.
begin traj_fewer_lines "$TRAJ"; head -n 110 "$BASE/$TRAJ" >"$T"; names "$(basename "$T")" lidar_frames_rot
traj_runs
# Poses without a PCD are LiDAR frames that were lost: gaps, tolerated.
begin traj_more_lines "$TRAJ"
awk '{ print; last = $0 } END { split(last, f, " ");
  for (i = 1; i <= 10; i++) printf "%d %s %s %s %s %s %s %s %.3f\n", f[1] + i, f[2], f[3], f[4], f[5], f[6], f[7], f[8], f[9] + 0.05 * i }' \
  "$BASE/$TRAJ" >"$T"
traj_runs_tolerated
begin traj_time_backwards "$TRAJ"; awk 'NR == 41 { t = $9 } NR == 42 { $9 = sprintf("%.3f", t - 1.0) } { print }' "$BASE/$TRAJ" >"$T"
traj_runs
begin traj_time_repeated "$TRAJ"; awk 'NR == 41 { t = $9 } NR == 42 { $9 = t } { print }' "$BASE/$TRAJ" >"$T"
traj_runs

# --- <seq>_labels.pkl ------------------------------------------------------------------------
begin labels_truncated "$LAB"; head -c $(($(stat -c %s "$BASE/$LAB") / 2)) "$BASE/$LAB" >"$T"
labels_runs
begin labels_folder "$LAB"; mkdir "$T"
labels_runs
begin labels_fifo "$LAB"; mkfifo "$T"
labels_runs
if needpy "labels_garbage labels_not_a_dict labels_deep_nesting labels_frame_num_* labels_second_person_missing labels_pose_* labels_wrong_type labels_point_frame_outside labels_other_frames"; then
  begin labels_garbage "$LAB"; dmg garbage "$T" 50000 3
  labels_runs
  begin labels_not_a_dict "$LAB"; dmg pickle_obj "$T" 'obj = [1, 2, 3, "frame_num"]'
  labels_runs
  begin labels_deep_nesting "$LAB"; dmg deep_pickle "$T" 100000
  labels_runs
  begin labels_frame_num_short "$LAB"; dmg pickle_edit "$BASE/$LAB" "$T" 'd["frame_num"] = d["frame_num"][:50]'
  labels_runs
  begin labels_frame_num_negative "$LAB"; dmg pickle_edit "$BASE/$LAB" "$T" 'd["frame_num"][2] = -2'
  labels_runs
  begin labels_frame_num_missing "$LAB"; dmg pickle_edit "$BASE/$LAB" "$T" 'del d["frame_num"]'
  labels_runs
  begin labels_second_person_missing "$LAB"; dmg pickle_edit "$BASE/$LAB" "$T" 'del d["second_person"]'
  labels_runs
  begin labels_pose_nan "$LAB"; dmg pickle_edit "$BASE/$LAB" "$T" 'd["second_person"]["pose"][5, 3] = nan'
  labels_runs
  begin labels_pose_shape "$LAB"; dmg pickle_edit "$BASE/$LAB" "$T" 'd["second_person"]["pose"] = d["second_person"]["pose"][:, :69].copy()'
  labels_runs
  begin labels_wrong_type "$LAB"; dmg pickle_edit "$BASE/$LAB" "$T" 'd["framerate"] = "twenty"; d["second_person"]["mocap_trans"] = "here"'
  labels_runs
  begin labels_point_frame_outside "$LAB"; dmg pickle_edit "$BASE/$LAB" "$T" 'd["second_person"]["point_frame"][3] = 99999'
  labels_runs
  begin labels_other_frames "$LAB"; dmg pickle_edit "$BASE/$LAB" "$T" 'd["first_person"]["lidar_traj"][:, 8] += 100.0'
  labels_runs
fi

# --- dataset_params.json ---------------------------------------------------------------------
begin dp_invalid_json "$DP"; head -c 500 "$BASE/$DP" >"$T"
dp_runs
begin dp_folder "$DP"; mkdir "$T"
dp_runs
begin dp_fifo "$DP"; mkfifo "$T"
dp_runs
if needpy "dp_wrong_types dp_missing_keys dp_lidar2cam_3x3"; then
  begin dp_wrong_types "$DP"; dmg json_edit "$BASE/$DP" "$T" 'd["lidar_framerate"] = "twenty"; d["lidar_sync"] = {"a": 1}'
  dp_runs
  begin dp_missing_keys "$DP"; dmg json_edit "$BASE/$DP" "$T" 'del d["RGB_info"]; del d["lidar_sync"]'
  dp_runs
  begin dp_lidar2cam_3x3 "$DP"; dmg json_edit "$BASE/$DP" "$T" 'd["RGB_info"]["lidar2cam"] = [r[:3] for r in d["RGB_info"]["lidar2cam"][:3]]'
  dp_runs
fi

# --- the MP4 ---------------------------------------------------------------------------------
begin mp4_missing "$MP4"; names "$(basename "$T")" "$SEQ"
run -t info "$SEQ"
run detect "$SEQ" --stride 30 --out "$OUT/det.txt"
run export "$SEQ" --out "$OUT/export" --what video --video-frames 10
# Cut in half: frames up to the damage may be read; the rest must not be invented.
begin mp4_truncated "$MP4"; head -c $(($(stat -c %s "$BASE/$MP4") / 2)) "$BASE/$MP4" >"$T"
mp4_runs -t
begin mp4_empty "$MP4"; : >"$T"
mp4_runs
begin mp4_folder "$MP4"; mkdir "$T"
mp4_runs
begin mp4_fifo "$MP4"; mkfifo "$T"
mp4_runs
if needpy "mp4_garbage mp4_middle_overwritten"; then
  begin mp4_garbage "$MP4"; dmg garbage "$T" 150000 4
  mp4_runs
  begin mp4_middle_overwritten "$MP4"
  cp "$BASE/$MP4" "$T"
  dmg garbage "$OUT/junk.bin" 20000 5
  dd if="$OUT/junk.bin" of="$T" bs=1 seek=60000 conv=notrunc status=none
  mp4_runs -t
fi

# --- the BVH ---------------------------------------------------------------------------------
begin bvh_truncated_hierarchy "$BVH"; head -c 1500 "$BASE/$BVH" >"$T"
bvh_runs
begin bvh_truncated_motion "$BVH"; head -c $(($(stat -c %s "$BASE/$BVH") * 2 / 3)) "$BASE/$BVH" >"$T"
bvh_runs
begin bvh_fifo "$BVH"; mkfifo "$T"
bvh_runs
begin bvh_bad_channel_count "$BVH"; sed '0,/CHANNELS 6/s//CHANNELS 7/' "$BASE/$BVH" >"$T"
bvh_runs
begin bvh_frames_lie "$BVH"; sed 's/^Frames:.*/Frames: 2000000000/' "$BASE/$BVH" >"$T"
bvh_runs
begin bvh_nan "$BVH"
awk 'found && ++n == 10 { $5 = "nan" } /^Frame Time/ { found = 1 } { print }' "$BASE/$BVH" >"$T"
bvh_runs
if needpy bvh_garbage; then
  begin bvh_garbage "$BVH"; dmg garbage "$T" 50000 6
  bvh_runs
fi

# --- the scene map PLY -----------------------------------------------------------------------
begin ply_truncated "$PLY"; head -c $(($(stat -c %s "$BASE/$PLY") / 3)) "$BASE/$PLY" >"$T"
ply_runs
begin ply_header_only "$PLY"; sed -n '1,/^end_header/p' "$BASE/$PLY" >"$T"
ply_runs
begin ply_vertex_count_lie "$PLY"
{ sed -n '1,/^end_header/p' "$BASE/$PLY" | sed 's/^element vertex .*/element vertex 4000000000/'
  tail -c +$(($(sed -n '1,/^end_header/p' "$BASE/$PLY" | wc -c) + 1)) "$BASE/$PLY"; } >"$T"
ply_runs
begin ply_fifo "$PLY"; mkfifo "$T"
ply_runs
if needpy ply_garbage; then
  begin ply_garbage "$PLY"; dmg garbage "$T" 200000 7
  ply_runs
fi

# --- human points JSON -----------------------------------------------------------------------
begin hp_gt_fifo "$HPGT"; mkfifo "$T"
hpgt_runs
if needpy "hp_gt_garbage hp_gt_wrong_fields"; then
  begin hp_gt_garbage "$HPGT"; dmg garbage "$T" 20000 8
  hpgt_runs
  begin hp_gt_wrong_fields "$HPGT"; dmg json_edit "$BASE/$HPGT" "$T" 'd[3]["indices"] = "all"; d[4]["frame_id"] = "four"'
  hpgt_runs
fi
if [[ $HAVE_HPSEQ == 1 ]]; then
  begin hp_seq_truncated "$HPSEQ"; head -c 5000 "$TOOLS/hp_seq.json" >"$T"
  hpseq_runs
  begin hp_seq_fifo "$HPSEQ"; mkfifo "$T"
  hpseq_runs
  if needpy hp_seq_index_out_of_range; then
    begin hp_seq_index_out_of_range "$HPSEQ"; dmg json_edit "$TOOLS/hp_seq.json" "$T" 'd[3]["indices"].append(99999999)'
    hpseq_runs
  fi
else
  skip_case "hp_seq_*" "segment could not write a reference <seq>_human_points.json (see $TOOLS/hp.log)"
fi

# --- detections: COCO JSON and MOT text ------------------------------------------------------
begin coco_truncated "$COCO"; head -c 3000 "$BASE/$COCO" >"$T"
coco_runs
begin coco_fifo "$COCO"; mkfifo "$T"
coco_runs
if needpy "coco_garbage coco_wrong_fields coco_keypoints_short"; then
  begin coco_garbage "$COCO"; dmg garbage "$T" 20000 9
  coco_runs
  begin coco_wrong_fields "$COCO"; dmg json_edit "$BASE/$COCO" "$T" 'd[5]["bbox"] = "145,89,22,55"; d[6]["image_id"] = [1]'
  coco_runs
  begin coco_keypoints_short "$COCO"; dmg json_edit "$BASE/$COCO" "$T" 'd[2]["keypoints"] = d[2]["keypoints"][:10]'
  coco_runs
fi
begin mot_garbage "$MOT"; printf 'this is\x01\x02 not, a MOT file\n\xff\xfe\n' >"$T"
mot_runs
begin mot_wrong_columns "$MOT"; awk -F, 'NR == 20 { print $1 "," $2 "," $3 "," $4; next } { print }' "$BASE/$MOT" >"$T"
mot_runs
begin mot_bad_frame "$MOT"; awk -F, -v OFS=, 'NR == 20 { $1 = "-5" } NR == 21 { $1 = "2.5" } { print }' "$BASE/$MOT" >"$T"
mot_runs
begin mot_fifo "$MOT"; mkfifo "$T"
mot_runs
# Both truth files of the tracker, damaged.
if needpy "gt_tracks_garbage gt_video_truth_garbage"; then
  begin gt_tracks_garbage ground_truth/tracks.json; dmg garbage "$T" 5000 10
  run track "$SEQ"
  begin gt_video_truth_garbage ground_truth/video_truth.npz; dmg garbage "$T" 5000 11
  run detect "$SEQ" --stride 30 --out "$OUT/det.txt"
fi

# --- ground_truth/smpl_gt.npz and the IMU npz ------------------------------------------------
begin gt_truncated "$GT"; head -c $(($(stat -c %s "$BASE/$GT") / 2)) "$BASE/$GT" >"$T"
gt_runs
begin gt_fifo "$GT"; mkfifo "$T"
gt_runs
if needpy "gt_nan gt_wrong_shape gt_tstamps_short imu_nan imu_wrong_shape"; then
  begin gt_nan "$GT"; dmg npz_edit "$BASE/$GT" "$T" 'd["poses"][10, 5] = np.nan'
  gt_runs
  begin gt_wrong_shape "$GT"; dmg npz_edit "$BASE/$GT" "$T" 'd["poses"] = d["poses"][:, :69].copy()'
  gt_runs
  begin gt_tstamps_short "$GT"; dmg npz_edit "$BASE/$GT" "$T" 'd["lidar_tstamps"] = d["lidar_tstamps"][:60].copy()'
  gt_runs
  begin imu_nan "$IMU"; dmg npz_edit "$BASE/$IMU" "$T" 'd["poses"][100, 7] = np.nan'
  imu_runs
  begin imu_wrong_shape "$IMU"; dmg npz_edit "$BASE/$IMU" "$T" 'd["trans"] = d["trans"][:, :2].copy()'
  imu_runs
fi
begin imu_truncated "$IMU"; head -c $(($(stat -c %s "$BASE/$IMU") / 2)) "$BASE/$IMU" >"$T"
imu_runs

# --- project file (.s4dproj) -----------------------------------------------------------------
proj_damaged_runs() {
  local sum size
  sum=$(md5sum <"$T" | cut -d' ' -f1)
  size=$(stat -c %s "$T")
  proj_runs
  proj_check_unchanged "$sum" "$size"
}
if needpy "proj_garbage proj_foreign_sqlite"; then
  begin proj_garbage "$PROJ"; dmg garbage "$T" 40000 13
  proj_damaged_runs
  begin proj_foreign_sqlite "$PROJ"; dmg sqlite_foreign "$T"
  proj_damaged_runs
fi
if [[ $HAVE_PROJ == 1 ]]; then
  begin proj_truncated "$PROJ"; head -c $(($(stat -c %s "$TOOLS/real.s4dproj") / 2)) "$TOOLS/real.s4dproj" >"$T"
  proj_damaged_runs
  if needpy proj_newer_schema; then
    begin proj_newer_schema "$PROJ"; dmg sqlite_exec "$TOOLS/real.s4dproj" "$T" 'PRAGMA user_version=99;'
    proj_damaged_runs
    begin proj_unknown_history "$PROJ"
    dmg sqlite_exec "$TOOLS/real.s4dproj" "$T" "INSERT INTO history(type, text, payload, created_at) VALUES ('no.such.command', 'bogus', '{\"x\":', '2026-01-01T00:00:00Z'); UPDATE history_state SET applied_seq = (SELECT MAX(seq) FROM history);"
    proj_damaged_runs
  fi
  begin proj_garbage_wal "$PROJ"; cp "$TOOLS/real.s4dproj" "$T"; head -c 8192 /dev/zero | tr '\0' 'W' >"$T-wal"
  proj_damaged_runs
else
  skip_case "proj_truncated, proj_newer_schema, proj_unknown_history, proj_garbage_wal" \
    "fit --project could not make a reference project (see $TOOLS/proj.log)"
fi
begin proj_empty "$PROJ"; : >"$T"
proj_damaged_runs
begin proj_folder "$PROJ"; mkdir "$T"
proj_runs
begin proj_fifo "$PROJ"; mkfifo "$T"
proj_runs

# --- paths -----------------------------------------------------------------------------------
# A sequence folder whose name is not UTF-8 (Latin-1 "seq_été"): it must just work.
begin path_latin1_folder
rm -rf -- "$SEQ"
SEQ="$CDIR/$(printf 'seq_\xe9t\xe9')"
cp -al "$BASE" "$SEQ"
run -t info "$SEQ"
run -t info "$SEQ" --json
run -t segment "$SEQ" --out "$OUT/hp.json"
run -t eval "$SEQ" --reference ground_truth
run -t export "$SEQ" --out "$OUT/export" --what labels,report
# --out under a regular file: exit 3 naming the file in the way.
begin path_out_under_file; names "$DP"
run export "$SEQ" --out "$SEQ/$DP/x" --what labels,report
run segment "$SEQ" --out "$SEQ/$DP/x/hp.json"
run map "$SEQ" --out "$SEQ/$DP/map.pcd"
run fit "$SEQ" --segment 0:39 --preset fast --out "$SEQ/$DP/fit.npz"
run make-labels "$SEQ" --out "$SEQ/$DP/labels.pkl"
run bvh2smpl "$SEQ/$BVH" --out "$SEQ/$DP/motion.npz"
run track "$SEQ" --out "$SEQ/$DP/tracks.txt"
# --out that exists (a non-empty folder, an existing file) without --force: a usage error.
begin path_out_exists_nonempty; names "$OUT/full" "full"
mkdir -p "$OUT/full"; echo keep >"$OUT/full/keep.txt"; echo keep >"$OUT/existing.npz"; echo keep >"$OUT/existing.pcd"
run -u export "$SEQ" --out "$OUT/full" --what labels,report
names "existing.npz"; run -u bvh2smpl "$SEQ/$BVH" --out "$OUT/existing.npz"
names "existing.pcd"; run -u map "$SEQ" --out "$OUT/existing.pcd"
[[ "$(cat "$OUT/full/keep.txt" "$OUT/existing.npz" "$OUT/existing.pcd")" == $'keep\nkeep\nkeep' ]] ||
  note "an existing output was changed without --force"
begin path_seq_missing; names "no_such_sequence"
run info "$CDIR/no_such_sequence"
run segment "$CDIR/no_such_sequence" --out "$OUT/hp.json"
run eval "$CDIR/no_such_sequence" --reference ground_truth
begin path_seq_is_file; names "not_a_folder"
echo "a file" >"$CDIR/not_a_folder"
run info "$CDIR/not_a_folder"
run segment "$CDIR/not_a_folder" --out "$OUT/hp.json"
run fit "$CDIR/not_a_folder" --segment 0:39 --preset fast
begin path_seq_empty_folder; names "empty_seq"
mkdir "$CDIR/empty_seq"
run -t info "$CDIR/empty_seq"
run segment "$CDIR/empty_seq" --out "$OUT/hp.json"
run fit "$CDIR/empty_seq" --segment 0:39 --preset fast
run eval "$CDIR/empty_seq" --reference ground_truth
run export "$CDIR/empty_seq" --out "$OUT/export" --what labels,report
# A full disk: a file size limit of 8 KiB (ulimit -f, SIGXFSZ ignored so writes fail with
# EFBIG). The outputs must fail by name, and no partial output be left.
begin disk_full
ULIMIT_F=8
names "${SEQNAME}_labels.pkl" "$OUT/export"; run export "$SEQ" --out "$OUT/export" --what labels,report
names "hp.json"; run segment "$SEQ" --out "$OUT/hp.json"
names "labels.pkl" "$HPSEQ"; run make-labels "$SEQ" --out "$OUT/labels.pkl"
names "map.pcd"; run map "$SEQ" --out "$OUT/map.pcd"
names "new.s4dproj"; run fit "$SEQ" --segment 0:39 --preset fast --project "$OUT/new.s4dproj"
ULIMIT_F=""
for f in "$OUT/new.s4dproj" "$OUT/labels.pkl" "$OUT/map.pcd"; do
  [[ -e "$f" ]] && note "$(basename "$f") is left behind after the failed write ($(stat -c %s "$f") bytes)"
done
end_case

# ---------------------------------------------------------------------------------------------
NOW_SUM=$(cd "$BASE" && find . -type f -print0 | sort -z | xargs -0 md5sum | md5sum | cut -d' ' -f1)
BASE_CHANGED=0
if [[ "$NOW_SUM" != "$BASE_SUM" ]]; then
  BASE_CHANGED=1
  NOTES+=("base: the base capture changed during the sweep (a command wrote into a hard-linked file)")
fi

echo
echo "== totals ($CASES cases, $RUNS runs; details in $TSV)"
for c in OK-named OK-usage CLEAN UNNAMED WRONG-CODE CRASH HANG; do
  printf '  %-10s %d\n' "$c" "${COUNT[$c]:-0}"
done
n_review=0; n_fail=0
for l in "${NOTOK[@]}"; do
  case "$l" in *"(FAIL,"*) n_fail=$((n_fail + 1)) ;; *) n_review=$((n_review + 1)) ;; esac
done
echo "  verdicts: ok $((RUNS - n_review - n_fail)), review $n_review, FAIL $n_fail"
if [[ ${#NOTOK[@]} -gt 0 ]]; then
  echo
  echo "== runs that are not OK-named / OK-usage / an acceptable CLEAN"
  printf '  %s\n' "${NOTOK[@]}"
fi
if [[ ${#NOTES[@]} -gt 0 ]]; then
  echo
  echo "== notes"
  printf '  %s\n' "${NOTES[@]}"
fi
if [[ ${#SKIPPED[@]} -gt 0 ]]; then
  echo
  echo "== skipped"
  printf '  %s\n' "${SKIPPED[@]}"
fi
echo "cases: $CASES  runs: $RUNS"
bad=$((${COUNT[CRASH]:-0} + ${COUNT[HANG]:-0} + ${COUNT[WRONG-CODE]:-0}))
if [[ $bad -gt 0 || $BASE_CHANGED == 1 ]]; then exit 1; fi
exit 0
