#!/usr/bin/env bash
# handmatch run on everything a user may hand it (docs/exit-codes.md): each bad
# input is one line on stderr and its documented exit code; each valid but odd
# input works.
#  - image patterns are parsed, never used as printf formats;
#  - 16-bit, RGBA and grey image sequences, RGBA backgrounds, 4000x3000 frames
#    (bounded memory), a gap in a sequence (said where);
#  - image sequences are timed by --fps (30 by default): the same frames as PNGs
#    and as a video give the same estimate;
#  - --background out of range, CLI errors, --show without a display, a
#    GStreamer pipeline with a missing element (the backend's reason shown);
#  - SIGINT: the last line complete, the summary printed, exit 0; a pipe gets
#    each line as it is made;
#  - handmatch calibrate on streams without a board, and a malformed --board.
set -euo pipefail
handdb=$1
handmatch=$2
convert=$3
grid=$4
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
test_name=handmatch_input_test
source "$(dirname "$0")/../test_lib.sh"

"$handdb" build --grid "$grid" --out "$dir/db.h5" --quiet > /dev/null
"$handdb" clip --out "$dir/clip" --frames 30 --background-frames 10 --seed 3 > /dev/null
run() { "$handmatch" run --db "$dir/db.h5" "$@"; }


# Image patterns: one %d or %0Nd, nothing else.
mkdir "$dir/p"
for pattern in '%s%s%s%s%s%s.png' '%n%04d.png' '%04d%04d.png' '%x.png' 'frame.png%'; do
  expect 2 "an image sequence takes exactly one %d" run --cam0 "$dir/p/$pattern" \
    --cam1 "$dir/clip/cam1.avi"
done
expect 2 "no image of the sequence exists" run --cam0 "$dir/p/%%%04d.png" --cam1 "$dir/clip/cam1.avi"

# The same frames as PNG sequences of other pixel types: the same estimate as the
# video, every frame timed at 30 fps.
"$convert" "$dir/clip/cam0.avi" "$dir/s16" --type bgr16 > /dev/null
"$convert" "$dir/clip/cam1.avi" "$dir/sa" --type bgra8 > /dev/null
"$convert" "$dir/clip/cam1.avi" "$dir/sg" --type gray8 > /dev/null
run --cam0 "$dir/clip/cam0.avi" --cam1 "$dir/clip/cam1.avi" --out "$dir/video.jsonl" 2> /dev/null
run --cam0 "$dir/s16/%04d.png" --cam1 "$dir/sa/%04d.png" --out "$dir/png.jsonl" 2> "$dir/png.err"
grep -q "timed at 30 fps (the default for image sequences" "$dir/png.err" || fail "rate not stated"
strip() { sed -e 's/,"latency_us":[0-9.]*//' "$1"; }
[ "$(strip "$dir/video.jsonl")" = "$(strip "$dir/png.jsonl")" ] \
  || fail "16-bit and RGBA PNGs gave another estimate than the video"
grep -q '"frame":39,"time":1.3,' "$dir/png.jsonl" || fail "image sequence not timed at 30 fps"
run --cam0 "$dir/s16/%04d.png" --cam1 "$dir/sg/%04d.png" --fps 10 --out "$dir/grey.jsonl" 2> /dev/null
grep -q '"frame":39,"time":3.9,' "$dir/grey.jsonl" || fail "--fps not used"
# RGBA background images.
"$convert" "$dir/clip/background0.png" "$dir/bg0.png" --type bgra8
"$convert" "$dir/clip/background1.png" "$dir/bg1.png" --type bgr16
run --cam0 "$dir/clip/cam0.avi" --cam1 "$dir/clip/cam1.avi" --bg0 "$dir/bg0.png" \
  --bg1 "$dir/bg1.png" --out "$dir/bg.jsonl" 2> /dev/null
[ "$(grep -c '"hand":true' "$dir/bg.jsonl")" -ge 29 ] || fail "RGBA backgrounds lost the hand"

# A gap in a sequence: the run ends there and says so.
cp -r "$dir/s16" "$dir/gap" && rm "$dir/gap/0025.png"
run --cam0 "$dir/gap/%04d.png" --cam1 "$dir/sa/%04d.png" --out "$dir/gap.jsonl" 2> "$dir/gap.err"
grep -q "gap/0025.png is missing but 14 later images exist" "$dir/gap.err" \
  || fail "the gap was not reported: $(cat "$dir/gap.err")"

# Frames of 4000x3000: scaled to the database's size, memory bounded.
"$handdb" clip --out "$dir/short" --frames 25 --background-frames 5 --seed 3 > /dev/null
"$convert" "$dir/short/cam0.avi" "$dir/big0" --type bgr8 --scale 12.5 > /dev/null
"$convert" "$dir/short/cam1.avi" "$dir/big1" --type bgr8 --scale 12.5 > /dev/null
run --cam0 "$dir/big0/%04d.png" --cam1 "$dir/big1/%04d.png" --background 5 --out "$dir/big.jsonl" \
  2> "$dir/big.err"
grep -q "4000x3000 scaled to 320x240" "$dir/big.err" || fail "large frames not scaled"
peak=$(sed -n 's/.*peak memory \([0-9]*\) MB.*/\1/p' "$dir/big.err")
[ "$peak" -lt 300 ] || fail "peak memory $peak MB on 4000x3000 frames"
[ "$(grep -c '"hand":true' "$dir/big.jsonl")" -ge 24 ] || fail "large frames lost the hand"

# Options and the command line.
v=("--cam0" "$dir/clip/cam0.avi" "--cam1" "$dir/clip/cam1.avi")
expect 2 "only 40 frames: --background 1000 leaves none" run "${v[@]}" --background 1000
expect 2 "background: Value -5 not in range" run "${v[@]}" --background -5
expect 2 "The following argument was not expected: --no-such-flag" run "${v[@]}" --no-such-flag
# The camera controls: V4L2 only (none here to take them), a size written WxH.
expect 2 "'640' is not WIDTHxHEIGHT" run "${v[@]}" --camera-size 640
expect 2 "cam0.avi: --camera-size, --camera-fps and --lock-exposure are for V4L2 cameras" \
  run "${v[@]}" --lock-exposure
expect 2 "camera-fps: must be 0 (the camera's) to 1000" run "${v[@]}" --camera-fps 5000
expect 2 "--db is required" "$handmatch" run --cam0 a --cam1 b
expect 3 "--show: cannot reach the display ':97'" env DISPLAY=:97 "$handmatch" run \
  --db "$dir/db.h5" "${v[@]}" --show --out "$dir/show.jsonl"
[ ! -e "$dir/show.jsonl" ] || fail "--show without a display started the run"
if gst-inspect-1.0 videotestsrc > /dev/null 2>&1; then
  run --cam0 "videotestsrc num-buffers=20 ! video/x-raw,width=320,height=240 ! videoconvert ! appsink" \
    --cam1 "videotestsrc num-buffers=20 pattern=ball ! video/x-raw,width=320,height=240 ! videoconvert ! appsink" \
    --out "$dir/gst.jsonl" 2> /dev/null
  [ "$(wc -l < "$dir/gst.jsonl")" -eq 10 ] || fail "the GStreamer test source did not run"
fi
expect 2 "no element \"nosuchsrc\"" run --cam0 "nosuchsrc ! appsink" --cam1 "$dir/clip/cam1.avi"

# Calibration from streams that show no board: one line naming them, exit 2,
# and no rig file left behind.
expect 2 "camera 0 never shows the whole 9x6 board (12 frames)" "$handmatch" calibrate \
  --cam0 "$dir/clip/cam0.avi" --cam1 "$dir/clip/cam1.avi" --out "$dir/rig.yaml" --max-frames 12
[ ! -e "$dir/rig.yaml" ] && [ ! -e "$dir/rig.yaml.partial" ] || fail "a rig file was left behind"
expect 2 "--board: '9by6' is not COLSxROWS" "$handmatch" calibrate --cam0 "$dir/clip/cam0.avi" \
  --cam1 "$dir/clip/cam1.avi" --out "$dir/rig.yaml" --board 9by6

# SIGINT while running: complete lines, a summary, exit 0; lines reach a pipe at once.
"$handdb" clip --out "$dir/long" --frames 150 --seed 4 > /dev/null
set +e
"$handmatch" run --db "$dir/db.h5" --cam0 "$dir/long/cam0.avi" --cam1 "$dir/long/cam1.avi" \
  --realtime --out "$dir/int.jsonl" 2> "$dir/int.err" &
pid=$!
# Once a dozen lines are out (however long the start-up takes on this machine).
for _ in $(seq 600); do
  [ "$(wc -l < "$dir/int.jsonl" 2> /dev/null || echo 0)" -gt 11 ] && break
  sleep 0.1
done
kill -INT "$pid"
wait "$pid"
rc=$?
set -e
[ "$rc" -eq 0 ] || fail "SIGINT: exit $rc"
grep -q "frame pairs (stopped)" "$dir/int.err" || fail "no summary after SIGINT"
lines=$(wc -l < "$dir/int.jsonl")
[ "$lines" -gt 10 ] && [ "$lines" -lt 150 ] || fail "SIGINT: $lines lines"
tail -c 2 "$dir/int.jsonl" | grep -q '}' || fail "the last line is not complete"
# Each line is flushed as it is made: at the clip's pace, lines arrive one by one
# about 33 ms apart, not in bunches.
run --cam0 "$dir/long/cam0.avi" --cam1 "$dir/long/cam1.avi" --realtime --max-frames 60 --out - \
  2> /dev/null | while IFS= read -r _; do printf '%s\n' "$EPOCHREALTIME"; done > "$dir/arrivals"
bunched=$(awk 'NR > 1 { if ($1 - prev < 0.005) b++ } { prev = $1 } END { print b + 0 }' "$dir/arrivals")
[ "$(wc -l < "$dir/arrivals")" -eq 60 ] && [ "$bunched" -lt 10 ] \
  || fail "lines reach a pipe in bunches ($bunched of 60 within 5 ms of the one before)"
echo "handmatch_input_test: ok"
