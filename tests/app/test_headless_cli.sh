#!/usr/bin/env bash
# End-to-end checks of the headless mode with no display: help, version, usage errors and
# their exit codes, synth + info on a light generated sequence.
set -u
BIN="$1"; TMP="$2"
rm -rf "$TMP"; mkdir -p "$TMP"
pass=0; fail=0
check() {  # check NAME EXPECTED_RC COMMAND...
  local name="$1" want="$2"; shift 2
  "$@" >"$TMP/out.txt" 2>"$TMP/err.txt"; local rc=$?
  if [ "$rc" -eq "$want" ]; then pass=$((pass+1)); else
    fail=$((fail+1)); echo "FAIL $name: exit $rc, expected $want"; cat "$TMP/err.txt"; fi
}
expect_text() {  # expect_text NAME FILE PATTERN
  if grep -q -- "$3" "$2"; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL $1: '$3' not in $2"; cat "$2"; fi
}
[ -z "${DISPLAY:-}" ] || { echo "DISPLAY must be unset"; exit 1; }

check version 0 "$BIN" --version;               expect_text version "$TMP/out.txt" "sloper4d-studio 0\."
check help 0 "$BIN" --headless help;            expect_text help "$TMP/out.txt" "synth"
expect_text help-info "$TMP/out.txt" "info"
check help-cmd 0 "$BIN" --headless help info;   expect_text help-cmd "$TMP/out.txt" "info SEQ"
check no-command 2 "$BIN" --headless
check unknown-command 2 "$BIN" --headless frobnicate; expect_text unknown "$TMP/err.txt" "unknown command"
check unknown-option 2 "$BIN" --headless info /tmp --bogus; expect_text bad-option "$TMP/err.txt" "unknown option --bogus"
check missing-arg 2 "$BIN" --headless info
check bad-input 3 "$BIN" --headless info "$TMP/does-not-exist"; expect_text bad-input "$TMP/err.txt" "does-not-exist"
check bad-level 2 "$BIN" --headless --log-level loud help

check synth 0 "$BIN" --headless synth --out "$TMP/seq" --seconds 5 --lidar-beams 16 --lidar-columns 128 --video 160x90 --json
check info 0 "$BIN" --headless info "$TMP/seq" --json
/usr/bin/python3 - "$TMP/out.txt" <<'PY' && pass=$((pass+1)) || { fail=$((fail+1)); echo "FAIL info-json"; cat "$TMP/out.txt"; }
import json, sys
d = json.load(open(sys.argv[1]))
s = d["streams"]
assert s["lidar"]["present"] and s["lidar"]["count"] == 100, s["lidar"]
assert abs(s["lidar"]["rate"] - 20.0) < 0.01, s["lidar"]["rate"]
assert s["trajectory"]["count"] == 100
for k in ("video", "labels", "scene_map", "mocap_bvh", "dataset_params"):
    assert s[k]["present"], k
assert s["lidar"]["problems"] == [] and s["trajectory"]["problems"] == []
PY
check info-text 0 "$BIN" --headless info "$TMP/seq"; expect_text info-text "$TMP/out.txt" "lidar: 100 items"

# A FIFO in place of a LiDAR frame is refused by name, never waited on.
cp -r "$TMP/seq" "$TMP/fifo_seq"
frame=$(ls "$TMP/fifo_seq/lidar_data/lidar_frames_rot" | sed -n 10p)
rm "$TMP/fifo_seq/lidar_data/lidar_frames_rot/$frame"
mkfifo "$TMP/fifo_seq/lidar_data/lidar_frames_rot/$frame"
check segment-fifo 3 timeout 120 "$BIN" --headless segment "$TMP/fifo_seq" --out "$TMP/fifo_points.json"
expect_text segment-fifo-named "$TMP/err.txt" "$frame: is a FIFO, not a regular file"
check info-fifo 0 timeout 60 "$BIN" --headless info "$TMP/fifo_seq"

# A LiDAR frame lost from the folder (or a folder in its place) is a gap: reported, and every
# other frame keeps its pose, labels row and truth (paired by time, not by listing position).
cp -r "$TMP/seq" "$TMP/gap_seq"
frame=$(ls "$TMP/gap_seq/lidar_data/lidar_frames_rot" | sort | sed -n 41p)
rm "$TMP/gap_seq/lidar_data/lidar_frames_rot/$frame"
check segment-complete 0 "$BIN" --headless segment "$TMP/seq" --json --out "$TMP/complete_points.json"
cp "$TMP/out.txt" "$TMP/complete.json"
check segment-gap 0 "$BIN" --headless segment "$TMP/gap_seq" --json
/usr/bin/python3 - "$TMP/out.txt" "$TMP/complete.json" <<'PY' && pass=$((pass+1)) || { fail=$((fail+1)); echo "FAIL segment-gap-json"; cat "$TMP/out.txt"; }
import json, sys
d, whole = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
assert d["gaps"] == [40] and whole["gaps"] == [], (d["gaps"], whole["gaps"])
assert d["frames"] == 99, d["frames"]
# Positional pairing put every later frame's truth one frame off (precision fell to 0.12).
assert d["truth"]["precision"] >= whole["truth"]["precision"] - 0.01, (d["truth"], whole["truth"])
assert d["truth"]["recall"] >= whole["truth"]["recall"] - 0.02, (d["truth"], whole["truth"])
PY
/usr/bin/python3 - "$TMP/gap_seq" <<'PY' && pass=$((pass+1)) || { fail=$((fail+1)); echo "FAIL segment-gap-file"; }
import json, glob, sys
d = json.load(open(glob.glob(sys.argv[1] + "/*_human_points.json")[0]))
ids = [f["frame_id"] for f in (d["frames"] if isinstance(d, dict) else d)]
assert 40 not in ids and ids[40] == 41 and len(ids) == 99, ids[35:45]
PY
check segment-gap-text 0 "$BIN" --headless segment "$TMP/gap_seq"
expect_text segment-gap-reported "$TMP/out.txt" "capture has 1 gap: frame 40"
check info-gap 0 "$BIN" --headless info "$TMP/gap_seq" --json
/usr/bin/python3 - "$TMP/out.txt" <<'PY' && pass=$((pass+1)) || { fail=$((fail+1)); echo "FAIL info-gap-json"; cat "$TMP/out.txt"; }
import json, sys
d = json.load(open(sys.argv[1]))
assert d["lidar_frames"] == 100 and d["lidar_gaps"] == [40], (d["lidar_frames"], d["lidar_gaps"])
assert any("1 gap: frame 40" in p for p in d["streams"]["lidar"]["problems"]), d["streams"]["lidar"]
PY
mkdir "$TMP/gap_seq/lidar_data/lidar_frames_rot/$frame"
check segment-gap-folder 0 "$BIN" --headless segment "$TMP/gap_seq"
expect_text segment-gap-folder-reported "$TMP/out.txt" "capture has 1 gap: frame 40"
check eval-gap 0 "$BIN" --headless eval "$TMP/gap_seq" --reference ground_truth --json
# A PCD at a time no trajectory pose has cannot be placed: bad input, named.
cp "$TMP/gap_seq/lidar_data/lidar_frames_rot/$(ls "$TMP/seq/lidar_data/lidar_frames_rot" | sort | sed -n 1p)" \
   "$TMP/gap_seq/lidar_data/lidar_frames_rot/1000000000_000.pcd"
check segment-unmatched 3 "$BIN" --headless segment "$TMP/gap_seq"
expect_text segment-unmatched-named "$TMP/err.txt" "1000000000_000.pcd"

# A trajectory that is there but cannot be read is bad input for the commands that pair by it;
# an empty frame folder too (segment wrote '0 frames' and exit 0).
cp -r "$TMP/seq" "$TMP/traj_seq"
sed -i '3s/^\([0-9]*\) [^ ]*/\1 nan/' "$TMP/traj_seq/lidar_data/lidar_trajectory.txt"
check segment-bad-trajectory 3 "$BIN" --headless segment "$TMP/traj_seq"
expect_text segment-bad-trajectory-named "$TMP/err.txt" "lidar_trajectory.txt"
check export-bad-trajectory 3 "$BIN" --headless export "$TMP/traj_seq" --out "$TMP/traj_out" --what labels
: > "$TMP/traj_seq/lidar_data/lidar_trajectory.txt"  # there but empty
for cmd in segment map trajcheck; do
  check "$cmd-empty-trajectory" 3 "$BIN" --headless $cmd "$TMP/traj_seq"
  expect_text "$cmd-empty-trajectory-named" "$TMP/err.txt" "lidar_trajectory.txt: holds no poses"
done
rm -f "$TMP/traj_seq/lidar_data/lidar_frames_rot/"*.pcd
cp "$TMP/seq/lidar_data/lidar_trajectory.txt" "$TMP/traj_seq/lidar_data/lidar_trajectory.txt"
check segment-no-frames 3 "$BIN" --headless segment "$TMP/traj_seq"
expect_text segment-no-frames-named "$TMP/err.txt" "lidar_frames_rot: holds no PCD frames"

# A folder or FIFO where the sequence's project should be is named, not silently skipped.
cp -r "$TMP/seq" "$TMP/proj_seq"
mkdir "$TMP/proj_seq/proj_seq.s4dproj"
check segment-project-folder 3 "$BIN" --headless segment "$TMP/proj_seq"
expect_text segment-project-folder-named "$TMP/err.txt" "proj_seq.s4dproj: is a directory"

# Labels made for other frames (their rows' LiDAR times are not the frames'): every command that
# pairs them with the capture says so, naming the labels (fit blamed the ground truth).
cp -r "$TMP/seq" "$TMP/other_seq"
/usr/bin/python3 - "$TMP/other_seq" <<'PY'
import glob, pickle, sys
path = glob.glob(sys.argv[1] + "/*_labels.pkl")[0]
d = pickle.load(open(path, "rb"))
d["first_person"]["lidar_traj"][:, 8] += 100.0
pickle.dump(d, open(path, "wb"))
PY
for cmd in fit sync segment; do
  check "$cmd-other-frames" 3 "$BIN" --headless $cmd "$TMP/other_seq"
  expect_text "$cmd-other-frames-named" "$TMP/err.txt" "_labels.pkl: first_person.lidar_traj: row 0 (frame_num 0) is at t=1634710315.000"
done

# Labels that do not hold what they index are bad input (3) in every command, named.
cp -r "$TMP/seq" "$TMP/nan_seq"
/usr/bin/python3 - "$TMP/nan_seq" <<'PY'
import glob, pickle, sys
import numpy as np
path = glob.glob(sys.argv[1] + "/*_labels.pkl")[0]
d = pickle.load(open(path, "rb"))
d["second_person"]["pose"][5, 3] = np.nan
pickle.dump(d, open(path, "wb"))
PY
check eval-nan-labels 3 "$BIN" --headless eval "$TMP/nan_seq" --reference ground_truth
expect_text eval-nan-named "$TMP/err.txt" "_labels.pkl: second_person.pose: row 5 is NaN or infinite"
check export-nan-labels 3 "$BIN" --headless export "$TMP/nan_seq" --out "$TMP/nan_out" --what labels,report
check fit-nan-labels 3 "$BIN" --headless fit "$TMP/nan_seq"

# Paths are bytes: a folder name that is not UTF-8 works in every output, escaped in JSON.
latin=$(printf 'seq_\xe9t\xe9')
cp -r "$TMP/seq" "$TMP/$latin"
check export-latin1 0 "$BIN" --headless export "$TMP/$latin" --out "$TMP/out_$latin" --what labels,report --json
/usr/bin/python3 - "$TMP/out.txt" "$TMP/out_$latin" <<'PY' && pass=$((pass+1)) || { fail=$((fail+1)); echo "FAIL export-latin1-json"; cat "$TMP/out.txt"; }
import glob, json, os, sys
d = json.load(open(sys.argv[1]))
assert "seq_\\xE9t\\xE9_report.json" in d["files"], d["files"]
reports = glob.glob(os.fsencode(sys.argv[2]) + b"/*_report.json")
assert len(reports) == 1, reports
assert json.load(open(reports[0]))["sequence"] == "seq_\\xE9t\\xE9"
PY
check info-latin1 0 "$BIN" --headless info "$TMP/$latin" --json
# An output path that cannot be made is bad input (3) naming it, not an internal error (1).
check export-out-under-file 3 "$BIN" --headless export "$TMP/seq" --out "$TMP/seq/dataset_params.json/x" --what labels
expect_text export-out-under-file-named "$TMP/err.txt" "dataset_params.json/x"

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
