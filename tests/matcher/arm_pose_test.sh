#!/usr/bin/env bash
# The arm pose (paper section 3.4) as a user runs it: rendered clips of a
# moving arm (handdb clip --arm, the test seed 4, unseen by the tuning of
# ArmOptions on seed 3), handmatch run --arm with the clip's rig as the
# cameras' calibration, then handmatch eval-file against the truth. The
# targets of issue 15, on medians: wrist <= 1 cm, forearm direction <= 3
# degrees, elbow <= 2 cm; the hand's placement turned within 3 degrees of the
# truth; and at least 90% of the frames with an arm pose.
# Conditions: the nominal rig, the cameras moved (placed), noise with clutter,
# a small and a large subject (each with its own forearm length, as given in
# advance). And the mistakes: --arm without --cameras, a bad forearm length.
set -euo pipefail
handdb=$1
handmatch=$2
grid=$3
rig=$4
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
test_name=arm_pose_test
source "$(dirname "$0")/../test_lib.sh"

"$handdb" build --grid "$grid" --out "$dir/db.h5" --quiet > /dev/null

check() {  # NAME FOREARM_LENGTH CLIP_OPTIONS...
  local name=$1 length=$2
  shift 2
  "$handdb" clip --out "$dir/$name" --frames 60 --frames-per-pose 15 --seed 4 --arm \
    --rig "$rig" "$@" > /dev/null
  "$handmatch" run --db "$dir/db.h5" --cam0 "$dir/$name/cam0.avi" --cam1 "$dir/$name/cam1.avi" \
    --cameras "$dir/$name/rig.yaml" --arm --forearm-length "$length" \
    --out "$dir/$name.jsonl" 2> "$dir/$name.log"
  grep -q "arm pose in" "$dir/$name.log" || fail "$name: no arm summary: $(cat "$dir/$name.log")"
  "$handmatch" eval-file --estimate "$dir/$name.jsonl" --truth "$dir/$name/ground_truth.jsonl" \
    --json > "$dir/$name.json"
  python3 - "$name" "$dir/$name.json" << 'PY' || fail "$name: targets missed"
import json, sys
name, path = sys.argv[1], sys.argv[2]
arm = json.load(open(path))["arm"]
found = arm["found"] / arm["frames"]
wrist, elbow, forearm = arm["wrist_m"]["median"], arm["elbow_m"]["median"], arm["forearm_deg"]["median"]
rotation = arm["hand_rotation_deg"]["median"]  # the hand's placement: frames with a hand
base = arm["baseline"]
print(f"{name}: arm pose in {100 * found:.0f}%; median wrist {100 * wrist:.2f} cm, elbow "
      f"{100 * elbow:.2f} cm, forearm {forearm:.2f} deg, upper arm "
      f"{arm['upper_arm_deg']['median']:.2f} deg, hand rotation {rotation:.2f} deg (baseline "
      f"{100 * base['wrist_m']['median']:.2f} cm, {100 * base['elbow_m']['median']:.2f} cm, "
      f"{base['forearm_deg']['median']:.2f} deg)")
sys.exit(0 if found >= 0.9 and wrist <= 0.01 and elbow <= 0.02 and forearm <= 3 and rotation <= 3
         else 1)
PY
}

check nominal 0.25
check placed 0.25 --orbit 15 --distance-spread 0.2 --roll 30
check noisy 0.25 --noise 6 --brightness 0.8 --clutter
check small 0.2125 --scale 0.85
check large 0.2875 --scale 1.15

# CSV rows carry the arm's columns.
"$handmatch" run --db "$dir/db.h5" --cam0 "$dir/nominal/cam0.avi" --cam1 "$dir/nominal/cam1.avi" \
  --cameras "$dir/nominal/rig.yaml" --arm --max-frames 15 --out "$dir/arm.csv" 2> /dev/null
head -1 "$dir/arm.csv" | grep -q ",arm_found,arm_wrist_x,.*,arm_confidence,note$" ||
  fail "no arm columns in the CSV header"
tail -1 "$dir/arm.csv" | grep -q ",1,[-0-9.]*,[-0-9.]*," || fail "no arm in the last CSV row"

expect 2 "the arm pose needs the cameras' calibration" "$handmatch" run --db "$dir/db.h5" \
  --cam0 "$dir/nominal/cam0.avi" --cam1 "$dir/nominal/cam1.avi" --arm
expect 2 "must be between 0.1 and 0.5 metres" "$handmatch" run --db "$dir/db.h5" \
  --cam0 "$dir/nominal/cam0.avi" --cam1 "$dir/nominal/cam1.avi" \
  --cameras "$dir/nominal/rig.yaml" --arm --forearm-length 2
echo "$test_name: ok"
