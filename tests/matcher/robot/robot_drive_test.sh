#!/usr/bin/env bash
# The whole chain as the README's main job runs it: rendered two-camera clips of
# scripted gestures -> handmatch run -> BH8 serial protocol on a pseudo-terminal
# -> handrobot-sim (MuJoCo, real time). Three things a user cares about:
#  1. a grasp in the input closes the simulated fingers round the cylinder and
#     they hold it while the hand is lifted (the object rises with the hand);
#  2. an open hand opens the simulated fingers again;
#  3. when the hand leaves the view the watchdog fires and the robot holds.
# Plus bad input: an unknown --robot, a broken mapping file.
set -euo pipefail
handdb=$1
handmatch=$2
sim=$3
grid=$4
mapping=$5
dir=$(mktemp -d)
pids=()
trap 'kill "${pids[@]}" 2>/dev/null || true; rm -rf "$dir"' EXIT
fail() { echo "robot_drive_test: $*"; exit 1; }

"$handdb" build --grid "$grid" --out "$dir/db.h5" --quiet > /dev/null

# Runs a clip into a fresh simulator; $1 = name, the rest = simulator flags.
drive() {
  local name=$1
  shift
  "$sim" --log "$dir/$name.sim.jsonl" --exit-on-hangup "$@" > "$dir/$name.pty" \
    2> "$dir/$name.sim.err" &
  local pid=$!
  pids+=("$pid")
  for _ in $(seq 100); do [ -s "$dir/$name.pty" ] && break; sleep 0.05; done
  "$handmatch" run --db "$dir/db.h5" --cam0 "$dir/$name/cam0.avi" --cam1 "$dir/$name/cam1.avi" \
    --out "$dir/$name.jsonl" --robot "barrett:$(head -1 "$dir/$name.pty")" --mapping "$mapping" \
    --realtime 2> "$dir/$name.err"
  wait "$pid"
  cat "$dir/$name.err" "$dir/$name.sim.err"
}
# The last simulated motor counts (F1 F2 F3 spread), space separated.
last_counts() {
  grep '"counts"' "$1" | tail -1 | sed 's/.*"counts":\[\([0-9,]*\)\].*/\1/' | tr ',' ' '
}

# 1 + 3: open, grasp (held 4 s), then the hand goes away for 3 s.
mkdir "$dir/grasp"
"$handdb" clip --out "$dir/grasp" --script open,grasp,grasp,grasp,grasp,away,away,away \
  --frames 240 --frames-per-pose 30 --seed 3 > /dev/null
mkdir "$dir/grasp_frames"
drive grasp --object --lift-on-grasp 0.1 --frames "$dir/grasp_frames" --frame-every 0.5
grep -q "lifted; object rose" "$dir/grasp.sim.err" || fail "the fingers never gripped the object"
rise=$(sed -n 's/.*object rose \(-\?[0-9.]*\) m.*/\1/p' "$dir/grasp.sim.err")
awk -v r="$rise" 'BEGIN { exit !(r > 0.05) }' || fail "the object was not carried up (rose $rise m of 0.1)"
grep -q "0 errors, 0 link drops" "$dir/grasp.err" || fail "the link reported errors"
# The hand is away from frame 160 (10 background frames + 150): after the 0.5 s
# timeout every frame is under the watchdog, and the commands stay where they were.
watchdog=$(grep -c '"state":"watchdog"' "$dir/grasp.jsonl")
[ "$watchdog" -ge 70 ] || fail "watchdog fired on $watchdog frames, expected >= 70"
first=$(grep -m1 '"state":"watchdog"' "$dir/grasp.jsonl" | sed 's/.*"counts":\(\[[0-9,]*\]\).*/\1/')
final=$(tail -1 "$dir/grasp.jsonl" | sed 's/.*"counts":\(\[[0-9,]*\]\).*/\1/')
[ "$first" = "$final" ] || fail "the robot did not hold under the watchdog: $first then $final"

# The report: the follow figures and a PNG strip of the cameras above the simulated hand.
"$sim" report --log "$dir/grasp.sim.jsonl" --estimate "$dir/grasp.jsonl" \
  --cam0 "$dir/grasp/cam0.avi" --cam1 "$dir/grasp/cam1.avi" --frames "$dir/grasp_frames" \
  --truth "$dir/grasp/ground_truth.jsonl" --mapping "$mapping" --out "$dir/strip.png" \
  > "$dir/report.txt"
cat "$dir/report.txt"
grep -q "the simulated hand follows .* s behind" "$dir/report.txt" || fail "report: no lag"
[ "$(grep -c "inner joint: target" "$dir/report.txt")" -eq 3 ] || fail "report: not every finger"
grep -q "operator (ground truth) vs simulated inner joints, correlation: index-F1 .* middle-F2 .* thumb-F3" \
  "$dir/report.txt" || fail "report: no operator line"
[ "$(head -c 4 "$dir/strip.png" | od -An -c | tr -d ' ')" = "211PNG" ] || fail "report: no PNG strip"

# 2: a grasp, then an open hand.
mkdir "$dir/open"
"$handdb" clip --out "$dir/open" --script grasp,grasp,open,open,open,open --frames 180 \
  --frames-per-pose 30 --seed 4 > /dev/null
drive open
closed=$(grep '"counts"' "$dir/open.sim.jsonl" | sed 's/.*"counts":\[\([0-9]*\),.*/\1/' | sort -n | tail -1)
read -r f1 f2 f3 _ <<< "$(last_counts "$dir/open.sim.jsonl")"
[ "$closed" -ge 12000 ] || fail "the grasp closed F1 only to $closed counts"
for c in "$f1" "$f2" "$f3"; do
  [ "$c" -le $((closed * 2 / 5)) ] || fail "the open hand left a finger at $c counts (closed: $closed)"
done

# Bad input: one line naming the problem, exit 2.
set +e
"$handmatch" run --db "$dir/db.h5" --cam0 "$dir/open/cam0.avi" --cam1 "$dir/open/cam1.avi" \
  --out "$dir/x.jsonl" --robot "tcp:nowhere" 2> "$dir/bad.err"
rc=$?
set -e
[ $rc -eq 2 ] && grep -q "^handmatch: --robot: 'tcp:nowhere' is neither" "$dir/bad.err" || fail "bad --robot: rc $rc"
printf 'format: handpose-robot-mapping\nversion: 1\nfingers:\n  F1: {human: toe}\n' > "$dir/bad.yaml"
set +e
"$handmatch" run --db "$dir/db.h5" --cam0 "$dir/open/cam0.avi" --cam1 "$dir/open/cam1.avi" \
  --out "$dir/x.jsonl" --robot udp::9 --mapping "$dir/bad.yaml" 2> "$dir/bad.err"
rc=$?
set -e
[ $rc -eq 2 ] && [ "$(wc -l < "$dir/bad.err")" -eq 1 ] && grep -q "bad.yaml:4: fingers.F1.human" "$dir/bad.err" \
  || fail "bad mapping: rc $rc, $(cat "$dir/bad.err")"
# A robot that is never reached: the estimate is still written, the run says so
# and exits 4 (robot unreachable).
set +e
"$handmatch" run --db "$dir/db.h5" --cam0 "$dir/open/cam0.avi" --cam1 "$dir/open/cam1.avi" \
  --out "$dir/x.jsonl" --robot "barrett:$dir/no-such-tty" --max-frames 20 2> "$dir/bad.err"
rc=$?
set -e
[ $rc -eq 4 ] && [ "$(wc -l < "$dir/x.jsonl")" -eq 20 ] \
  && grep -q "no-such-tty: link down (.*cannot open: No such file or directory); retrying" "$dir/bad.err" \
  && grep -q "(not connected: " "$dir/bad.err" || fail "unreachable robot: rc $rc, $(cat "$dir/bad.err")"
# The simulator's own bad input: one line, exit 2.
printf '<mujoco><worldbody><body name="x"></worldbody></mujoco>' > "$dir/bad.xml"
for args in "--model $dir/missing.xml" "--model $dir/bad.xml" \
            "report --log $dir/missing.jsonl --estimate $dir/grasp.jsonl --cam0 a --cam1 b --frames . --out x.png"; do
  set +e
  # shellcheck disable=SC2086
  "$sim" $args > /dev/null 2> "$dir/bad.err"
  rc=$?
  set -e
  [ $rc -eq 2 ] && [ "$(wc -l < "$dir/bad.err")" -eq 1 ] && grep -q "^handrobot-sim: $dir/" "$dir/bad.err" \
    || fail "handrobot-sim $args: rc $rc, $(cat "$dir/bad.err")"
done
echo "robot_drive_test: grasp held (object rose $rise m), watchdog on $watchdog frames, open hand opened ($f1 $f2 $f3 after $closed)"
