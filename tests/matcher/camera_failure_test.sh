#!/usr/bin/env bash
# A failed camera never moves the robot: a clip where, while the operator holds
# the hand still, a lens cap covers either camera, glare or noise fills one, and
# the scene's lighting drops to half or rises by 70%. Every such frame must be
# "no hand" and the robot must hold (on_lost: hold) or open (on_lost: open),
# never close. The robot is a UDP stream; what the safety guard sent is in the
# results' robot field.
set -euo pipefail
handdb=$1
handmatch=$2
grid=$3
mapping=$4
checker=$5
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT

"$handdb" build --grid "$grid" --out "$dir/db.h5" --quiet > /dev/null
mkdir "$dir/clip"
# A second a failure: the watchdog (0.5 s) leaves half of it to open the
# fingers, however closed the estimate of the open hand before it left them.
"$handdb" clip --out "$dir/clip" --frames-per-pose 30 --frames 360 --seed 5 \
  --script open,cap0,open,glare1,open,noise0,open,dim,pinch,bright,open,cap1 > /dev/null
for mode in hold open; do
  sed "s/on_lost: hold/on_lost: $mode/" "$mapping" > "$dir/$mode.yaml"
  "$handmatch" run --db "$dir/db.h5" --cam0 "$dir/clip/cam0.avi" --cam1 "$dir/clip/cam1.avi" \
    --robot udp:127.0.0.1:9 --mapping "$dir/$mode.yaml" --out "$dir/$mode.jsonl" 2> "$dir/$mode.err" \
    || { cat "$dir/$mode.err"; exit 1; }
  python3 "$checker" "$dir/clip/ground_truth.jsonl" "$dir/$mode.jsonl" \
    $([ "$mode" = open ] && echo --open)
done
# The open hand between the failures is still tracked.
tracked=$(grep -c '"state":"tracking"' "$dir/hold.jsonl")
[ "$tracked" -ge 100 ] || { echo "camera_failure_test: only $tracked frames tracked"; exit 1; }
echo "camera_failure_test: ok"
