#!/usr/bin/env bash
# The main job on the bundled default: builds the small pose database
# (models/grids/small.yaml, 3,440 poses) on the spot, starts the simulated
# Barrett hand (handrobot-sim, MuJoCo) on a pseudo-terminal, runs the matcher on
# the bundled two-camera clip (models/clips/demo) at its frame rate driving the
# simulated hand over the BH8 serial protocol, then prints how the simulated
# fingers followed, writes a PNG strip (input frames above the simulated hand)
# and compares the estimate with the clip's ground truth.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
out=build/demo
mkdir -p "$out"
clip=models/clips/demo
# --resume: a demo interrupted earlier continues where it stopped.
build/bin/handdb build --grid models/grids/small.yaml --out "$out/small.h5" --resume
rm -rf "$out/sim_frames" && mkdir -p "$out/sim_frames"
build/bin/handrobot-sim --log "$out/sim.jsonl" --frames "$out/sim_frames" --exit-on-hangup \
  >"$out/sim.pty" 2>"$out/sim.log" &
sim=$!
trap 'kill $sim 2>/dev/null || true' EXIT
for _ in $(seq 50); do [ -s "$out/sim.pty" ] && break; sleep 0.1; done
pty=$(head -1 "$out/sim.pty")
build/bin/handmatch run --db "$out/small.h5" --cam0 "$clip/cam0.avi" --cam1 "$clip/cam1.avi" \
  --background 10 --out "$out/estimate.jsonl" --robot "barrett:$pty" \
  --mapping models/robots/bh8_direct.yaml --realtime
wait $sim || true
trap - EXIT
cat "$out/sim.log"
build/bin/handrobot-sim report --log "$out/sim.jsonl" --estimate "$out/estimate.jsonl" \
  --cam0 "$clip/cam0.avi" --cam1 "$clip/cam1.avi" --frames "$out/sim_frames" \
  --truth "$clip/ground_truth.jsonl" --mapping models/robots/bh8_direct.yaml \
  --out "$out/robot_strip.png"
build/bin/handmatch eval-file --estimate "$out/estimate.jsonl" --truth "$clip/ground_truth.jsonl"
echo "demo: estimate in $out/estimate.jsonl, simulated hand in $out/sim.jsonl and $out/robot_strip.png"
