#!/usr/bin/env bash
# The batch example's whole chain (sync, track, segment, fit --accept, export, eval) on a
# generated capture, checked against its ground truth with Python's pickle + numpy: the
# exported labels carry the accepted fit as second_person opt_pose / opt_trans, whose
# translation error is at most half the IMU's; the evaluation and the report agree.
set -u
BIN="$1"; TMP="$2"; SRC="$3"
rm -rf "$TMP"; mkdir -p "$TMP"
pass=0; fail=0
ok() { pass=$((pass+1)); }
bad() { fail=$((fail+1)); echo "FAIL $*"; }

"$BIN" --headless synth --out "$TMP/seq007_chain" --seconds 8 --seed 7 --lidar-beams 64 \
  --lidar-columns 512 --video 320x180 > "$TMP/synth.txt" 2>&1 || { echo "synth failed"; cat "$TMP/synth.txt"; exit 1; }

STUDIO="$BIN" WHAT=labels,report bash "$SRC/scripts/batch_example.sh" "$TMP/seq007_chain" "$TMP/out" \
  > "$TMP/chain.txt" 2>&1
rc=$?
[ "$rc" -eq 0 ] && ok || { bad "chain exit $rc"; cat "$TMP/chain.txt"; }
grep -q "^seq007_chain 0 ok done$" "$TMP/out/status.txt" && ok || { bad "status line"; cat "$TMP/out/status.txt"; }
for f in sync track segment fit; do
  [ -s "$TMP/out/seq007_chain.work/$f.json" ] && ok || bad "no $f.json"
done

/usr/bin/python3 - "$TMP" <<'PY' && ok || bad "labels, fit, eval and report check"
import json, pickle, sys
import numpy as np
tmp = sys.argv[1]
work = tmp + "/out/seq007_chain.work"
fit = json.load(open(work + "/fit.json"))
segs = fit["segments"]
assert segs, "no segments"
accepted = [s for s in segs if s.get("accepted")]
failed = [s for s in segs if s["state"] == "failed"]
assert len(accepted) + len(failed) == len(segs), segs
assert accepted, "no segment accepted"
for s in failed:
    assert s["failure"], s

d = pickle.load(open(tmp + "/out/seq007_chain/seq007_chain_labels.pkl", "rb"))
sp = d["second_person"]
opt_t = np.asarray(sp["opt_trans"], dtype=float)
imu_t = np.asarray(sp["mocap_trans"], dtype=float)
gt = np.load(tmp + "/seq007_chain/ground_truth/smpl_gt.npz")
gt_t = np.asarray(gt["trans"], dtype=float)
assert opt_t.shape == imu_t.shape == gt_t.shape, (opt_t.shape, imu_t.shape, gt_t.shape)
err_opt = np.linalg.norm(opt_t - gt_t, axis=1).mean()
err_imu = np.linalg.norm(imu_t - gt_t, axis=1).mean()
print("opt_trans error %.1f mm, IMU %.1f mm" % (1000 * err_opt, 1000 * err_imu))
assert err_opt <= 0.5 * err_imu, (err_opt, err_imu)
assert np.asarray(sp["opt_pose"]).shape == (len(d["frame_num"]), 72)

ev = json.load(open(tmp + "/out/seq007_chain.eval.json"))
rep = json.load(open(tmp + "/out/seq007_chain/seq007_chain_report.json"))
assert rep["project"].endswith("seq007_chain.work/seq007_chain.s4dproj"), rep["project"]
assert rep["accepted_segments"] == len(accepted), (rep["accepted_segments"], len(accepted))
assert abs(ev["g_mpjpe"] - rep["evaluation"]["g_mpjpe"]) < 1e-9, (ev["g_mpjpe"], rep["evaluation"]["g_mpjpe"])
# eval --project reads the accepted fits: the fit's own G-MPJPE, well under the IMU's.
gt_fit = fit["ground_truth"]
assert abs(ev["g_mpjpe"] - gt_fit["fit"]["g_mpjpe_mm"]) < 0.5, (ev["g_mpjpe"], gt_fit)
assert ev["g_mpjpe"] < 0.5 * gt_fit["imu"]["g_mpjpe_mm"], (ev["g_mpjpe"], gt_fit)
PY

# A second run skips the finished sequence.
STUDIO="$BIN" bash "$SRC/scripts/batch_example.sh" "$TMP/seq007_chain" "$TMP/out" > "$TMP/again.txt" 2>&1
grep -q "already done" "$TMP/again.txt" && ok || { bad "rerun not skipped"; cat "$TMP/again.txt"; }

# fits: list and decide the stored fits (one undo step), as the Fit dock does.
P="$TMP/out/seq007_chain.work/seq007_chain.s4dproj"
"$BIN" --headless fits "$TMP/seq007_chain" --project "$P" --reject all --json > "$TMP/fits.json" 2>"$TMP/fits.err"
[ $? -eq 0 ] && ok || { bad "fits --reject"; cat "$TMP/fits.err"; }
/usr/bin/python3 - "$TMP/fits.json" <<'PY' && ok || bad "fits json"
import json, sys
j = json.load(open(sys.argv[1]))
assert j["changed"], j
assert all(f["state"] == "rejected" for f in j["fits"]), j["fits"]
# fit --project stores each segment's errors against the truth, as the Fit dock does.
assert all(f["fit_g_mpjpe_mm"] < f["imu_g_mpjpe_mm"] for f in j["fits"]), j["fits"]
assert not any(f["stale"] for f in j["fits"]), j["fits"]
PY
"$BIN" --headless fits "$TMP/seq007_chain" --project "$P" --accept 0:x > /dev/null 2>&1
[ $? -eq 2 ] && ok || bad "fits bad range is a usage error"
"$BIN" --headless fits "$TMP/seq007_chain" --project "$TMP/none.s4dproj" > /dev/null 2>&1
[ $? -eq 3 ] && ok || bad "fits on a missing project is bad input"
[ ! -e "$TMP/none.s4dproj" ] && ok || bad "fits created a project"

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
