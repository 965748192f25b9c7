#!/usr/bin/env bash
# The RGB-D front end as a user runs it: a rendered Kinect clip (handdb
# rgbd-clip) -> handmatch rgbd -> the BH8 serial protocol on a pseudo-terminal
# -> handrobot-sim (MuJoCo). Checks that hands and fingertips are found, that
# the simulated hand is driven, the evaluation, the overlay, and bad input.
set -euo pipefail
handdb=$1
handmatch=$2
sim=$3
dir=$(mktemp -d)
pids=()
trap 'kill "${pids[@]}" 2>/dev/null || true; rm -rf "$dir"' EXIT
test_name=rgbd_front_end_test
source "$(dirname "$0")/../../test_lib.sh"

"$handdb" rgbd-clip --out "$dir/clip" --frames 60 --motion yaw --seed 21 > /dev/null 2>&1
[ "$(grep -vc '^#' "$dir/clip/associations.txt")" -eq 60 ] || fail "the clip has not 60 frames"

# The roll family keeps the hand in the sensor's range (the test seed whose
# clip brought the thumb to 0.67 m), and the truth never calls a fingertip
# nearer than the sensor's 0.7 m visible: it has no depth there.
"$handdb" rgbd-clip --out "$dir/roll" --frames 12 --motion roll --seed 2019 > /dev/null 2>&1
python3 - "$dir/roll/ground_truth.jsonl" <<'PY' || fail "a roll clip's fingertips out of range"
import json, sys
for line in open(sys.argv[1]):
    frame = json.loads(line)
    for tip in frame["hands"][0]["fingertips"].values():
        if tip["xyz"][2] < 0.7 and tip["visible"]:
            sys.exit("frame %d: a tip at %.3f m marked visible" % (frame["frame"], tip["xyz"][2]))
        if tip["xyz"][2] < 0.72:
            sys.exit("frame %d: a tip at %.3f m" % (frame["frame"], tip["xyz"][2]))
PY

# Into the simulated hand.
"$sim" --log "$dir/sim.jsonl" --exit-on-hangup > "$dir/pty" 2> "$dir/sim.err" &
pids+=($!)
for _ in $(seq 100); do [ -s "$dir/pty" ] && break; sleep 0.05; done
"$handmatch" rgbd --input "$dir/clip" --out "$dir/out.jsonl" --robot "barrett:$(head -1 "$dir/pty")" \
  --overlay "$dir/overlay" 2> "$dir/run.err" || { cat "$dir/run.err"; fail "handmatch rgbd failed"; }
wait "${pids[0]}" || true
cat "$dir/run.err"
[ "$(wc -l < "$dir/out.jsonl")" -eq 60 ] || fail "not one line per frame"
with_tips=$(grep -c '"fingertips":{"thumb":{' "$dir/out.jsonl" || true)
[ "$with_tips" -ge 20 ] || fail "a thumb tip was found in only $with_tips of 60 frames"
tracking=$(grep -c '"state":"tracking"' "$dir/out.jsonl" || true)
[ "$tracking" -ge 20 ] || fail "the robot followed the hand in only $tracking frames"
grep -q '"counts"' "$dir/sim.jsonl" || fail "the simulated hand received no commands"
[ "$(head -c 4 "$dir/overlay/000030.png" | od -An -c | tr -d ' ')" = "211PNG" ] || fail "no overlay PNG"

# The evaluation against the clip's truth: one line with the paper's rates.
"$handmatch" rgbd-eval --input "$dir/clip" --json > "$dir/eval.json"
grep -q '"frames":60' "$dir/eval.json" || fail "rgbd-eval did not evaluate 60 frames"
five=$(sed -n 's/.*"five":\([0-9.]*\).*/\1/p' "$dir/eval.json")
[ -n "$five" ] || fail "rgbd-eval printed no five-finger rate"
# The paper's criterion on this clip (93.3% when a thumb curled in front of
# the palm took its label from its direction round the palm's centre: the
# little finger's, the others shifted by one).
awk -v f="$five" 'BEGIN { exit !(f >= 97) }' || fail "five fingers correct in only $five% of frames"

# Bad input: one line naming the file, exit 2; no device: exit 3.
expect 2 "$dir/none: no such RGB-D folder" "$handmatch" rgbd --input "$dir/none"
cp -r "$dir/clip" "$dir/v99"
sed -i 's/"version": 1/"version": 99/' "$dir/v99/rgbd.json"
expect 2 "v99/rgbd.json: format version 99" "$handmatch" rgbd --input "$dir/v99"
# A bad frame of a recording is that frame lost (no hand, a warning naming
# the file), as a camera's undecodable frame is; the run goes on.
cp -r "$dir/clip" "$dir/d8"
cp "$dir/clip/rgb/000003.png" "$dir/d8/depth/000003.png"
rm "$dir/d8/rgb/000005.png"
"$handmatch" rgbd --input "$dir/d8" --out "$dir/d8.jsonl" 2> "$dir/d8.err"
grep -q "d8/depth/000003.png: a depth image must be one 16-bit channel" "$dir/d8.err" ||
  fail "no warning for the 8-bit depth image: $(cat "$dir/d8.err")"
grep -q "d8/rgb/000005.png" "$dir/d8.err" || fail "no warning for the missing colour image"
[ "$(wc -l < "$dir/d8.jsonl")" -eq 60 ] || fail "the run did not go on past the bad frames"
grep '"frame":3,' "$dir/d8.jsonl" | grep -q '"hands":\[\]' || fail "the bad frame has a hand"
expect 3 "no Kinect found" "$handmatch" rgbd --input kinect
echo "rgbd_front_end_test: ok ($with_tips frames with a thumb, $tracking tracking, five fingers $five%)"
