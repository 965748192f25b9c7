#!/usr/bin/env bash
# handmatch run as a user runs it, on a clip rendered by the builder:
#  1. one JSON line per frame pair with the documented fields; hand-free frames
#     are marked "hand": false; the placement is found and printed;
#  2. bad input is one line on stderr and exit code 2: a missing video, a
#     truncated database, streams of different sizes; streams of different
#     lengths stop with a message.
set -euo pipefail
handdb=$1
handmatch=$2
grid=$3
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
test_name=handmatch_cli_test
source "$(dirname "$0")/../test_lib.sh"

"$handdb" build --grid "$grid" --out "$dir/db.h5" --quiet > /dev/null
"$handdb" clip --out "$dir/clip" --frames 30 --background-frames 10 --seed 3 > /dev/null

# The background from the still images: the 10 hand-free frames are estimated too.
"$handmatch" run --db "$dir/db.h5" --cam0 "$dir/clip/cam0.avi" --cam1 "$dir/clip/cam1.avi" \
  --bg0 "$dir/clip/background0.png" --bg1 "$dir/clip/background1.png" \
  --out "$dir/out.jsonl" 2> "$dir/err.txt"
cat "$dir/err.txt"
[ "$(wc -l < "$dir/out.jsonl")" -eq 40 ] || fail "expected 40 lines"
[ "$(grep -c '"hand":false' "$dir/out.jsonl")" -eq 10 ] || fail "the 10 hand-free frames are not marked"
[ "$(grep -c '"hand":true' "$dir/out.jsonl")" -ge 29 ] || fail "the hand was lost"
line=$(sed -n 20p "$dir/out.jsonl")
for field in '"frame":19' '"time":' '"angles":{"thumb_cm_flexion":' '"index_pip_flexion":' \
             '"joints":{"wrist":' '"pinky-finger-tip":' '"camera":' '"candidates":' '"distance":' \
             '"confidence":' '"latency_us":'; do
  echo "$line" | grep -q "$field" || fail "line 20 lacks $field: $line"
done
grep -q "placement from .* frames: camera 0 as the database (palm), camera 1 as the database" \
  "$dir/err.txt" || fail "placement not reported"

# CSV output has a header and a row per frame pair.
"$handmatch" run --db "$dir/db.h5" --cam0 "$dir/clip/cam0.avi" --cam1 "$dir/clip/cam1.avi" \
  --out "$dir/out.csv" 2> /dev/null
[ "$(wc -l < "$dir/out.csv")" -eq 31 ] || fail "CSV: expected a header and 30 rows"
head -1 "$dir/out.csv" | grep -q "^frame,time,hand,camera,candidates" || fail "CSV header"

expect 2 "no such video file" \
  "$handmatch" run --db "$dir/db.h5" --cam0 "$dir/none.avi" --cam1 "$dir/clip/cam1.avi"
head -c 100000 "$dir/db.h5" > "$dir/cut.h5"
expect 2 "cut.h5: corrupt or truncated" \
  "$handmatch" run --db "$dir/cut.h5" --cam0 "$dir/clip/cam0.avi" --cam1 "$dir/clip/cam1.avi"
head -c 3000 "$dir/clip/cam0.avi" > "$dir/broken.avi"
expect 2 "broken.avi: " \
  "$handmatch" run --db "$dir/db.h5" --cam0 "$dir/broken.avi" --cam1 "$dir/clip/cam1.avi"
sed -e 's/width: 320/width: 160/' -e 's/height: 240/height: 120/' \
  -e 's/cx: 159.5/cx: 79.5/' -e 's/cy: 119.5/cy: 59.5/' -e 's/fx: 600/fx: 300/' -e 's/fy: 600/fy: 300/' \
  "$(dirname "$grid")/../rigs/default.yaml" > "$dir/small_rig.yaml"
"$handdb" clip --out "$dir/small" --frames 5 --rig "$dir/small_rig.yaml" > /dev/null
expect 2 "cam1.avi: frames are 160x120, camera 0's are 320x240" \
  "$handmatch" run --db "$dir/db.h5" --cam0 "$dir/clip/cam0.avi" --cam1 "$dir/small/cam1.avi"

# Streams of different lengths: the shorter one ends the run, with a message.
"$handdb" clip --out "$dir/short" --frames 5 --seed 3 > /dev/null
"$handmatch" run --db "$dir/db.h5" --cam0 "$dir/clip/cam0.avi" --cam1 "$dir/short/cam1.avi" \
  --out "$dir/short.jsonl" 2> "$dir/e.txt"
grep -q "short/cam1.avi ended after 15 frames" "$dir/e.txt" || fail "no end-of-stream message: $(cat "$dir/e.txt")"
[ "$(wc -l < "$dir/short.jsonl")" -eq 5 ] || fail "expected 5 lines from the shorter stream"
# Two live sources (GStreamer test pipelines at 60 fps): each pair is grabbed
# from both before either is decoded, the lines say how far apart the grabs
# were (within a frame period of two free-running cameras, with slack for a
# loaded machine), the end of the run sums it up; recorded clips say nothing.
live() {
  echo "videotestsrc is-live=true num-buffers=40 pattern=$1 ! video/x-raw,width=320,height=240,framerate=60/1 ! videoconvert ! appsink"
}
"$handmatch" run --db "$dir/db.h5" --cam0 "$(live smpte)" --cam1 "$(live ball)" \
  --out "$dir/live.jsonl" 2> "$dir/live.txt"
[ "$(grep -c '"grab_gap_ms":' "$dir/live.jsonl")" -eq 30 ] || fail "live lines lack grab_gap_ms"
python3 - "$dir/live.jsonl" <<'PY' || fail "grabs too far apart"
import json, sys
gaps = [abs(json.loads(line)["grab_gap_ms"]) for line in open(sys.argv[1])]
sys.exit(0 if max(gaps) < 50 and sum(gaps) / len(gaps) < 25 else 1)
PY
grep -q "capture: 30 pairs, the two grabs .* ms apart on average" "$dir/live.txt" ||
  fail "no capture summary: $(cat "$dir/live.txt")"
if grep -q grab_gap_ms "$dir/out.jsonl"; then fail "a recorded clip has grab_gap_ms"; fi
echo "handmatch_cli_test: ok"
