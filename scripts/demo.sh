#!/usr/bin/env bash
# The main job on the bundled default: renders the hand in three poses from both
# cameras of the default rig and prints their silhouette features.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
out=build/demo
mkdir -p "$out"
poses=("" "index_mcp_flexion=30,index_pip_flexion=60,middle_mcp_flexion=30,middle_pip_flexion=60"
       "thumb_cm_flexion=30,wrist_flexion=30,forearm_rotation=45")
for i in "${!poses[@]}"; do
  for cam in 0 1; do
    build/bin/handdb render --pose "${poses[$i]}" --camera "$cam" --out "$out/pose${i}_cam${cam}.png"
    build/bin/handdb render --pose "${poses[$i]}" --camera "$cam" --shaded --out "$out/pose${i}_cam${cam}_shaded.png"
    echo "== pose $i (${poses[$i]:-rest}), camera $cam"
    build/bin/handdb features "$out/pose${i}_cam${cam}.png" --picture "$out/pose${i}_cam${cam}_features.png" | sed -n '4,8p'
  done
done
echo "demo: images in $out/"
