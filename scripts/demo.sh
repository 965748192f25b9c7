#!/usr/bin/env bash
# The main job on the bundled default: builds the small pose database
# (models/grids/small.yaml, 3,440 poses) on the spot and runs the matcher on the
# bundled two-camera clip (models/clips/demo), then compares the estimate with
# the clip's ground truth.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
out=build/demo
mkdir -p "$out"
clip=models/clips/demo
# --resume: a demo interrupted earlier continues where it stopped.
build/bin/handdb build --grid models/grids/small.yaml --out "$out/small.h5" --resume
build/bin/handmatch run --db "$out/small.h5" --cam0 "$clip/cam0.avi" --cam1 "$clip/cam1.avi" \
  --background 10 --out "$out/estimate.jsonl"
build/bin/handmatch eval-file --estimate "$out/estimate.jsonl" --truth "$clip/ground_truth.jsonl"
echo "demo: estimate in $out/estimate.jsonl"
