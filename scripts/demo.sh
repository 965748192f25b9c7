#!/usr/bin/env bash
# The main job on the bundled default: builds the small pose database
# (models/grids/small.yaml, 3,440 poses, both cameras of the default rig),
# summarises it, draws one entry and re-renders a sample to verify it.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
out=build/demo
mkdir -p "$out"
handdb=build/bin/handdb
"$handdb" grid models/grids/small.yaml
# --resume: a demo interrupted earlier continues where it stopped.
"$handdb" build --grid models/grids/small.yaml --out "$out/small.h5" --resume
"$handdb" inspect "$out/small.h5"
"$handdb" inspect "$out/small.h5" --entry 2500 --picture "$out/entry_2500.png" | tail -n 1
"$handdb" render --pose "index_mcp_flexion=40,index_pip_flexion=70,thumb_cm_flexion=25" \
  --camera 0 --shaded --out "$out/shaded_camera0.png"
"$handdb" render --pose "index_mcp_flexion=40,index_pip_flexion=70,thumb_cm_flexion=25" \
  --camera 1 --shaded --out "$out/shaded_camera1.png"
"$handdb" verify "$out/small.h5" --sample 20
echo "demo: database and pictures in $out/"
