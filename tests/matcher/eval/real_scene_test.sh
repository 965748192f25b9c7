#!/usr/bin/env bash
# Extraction in real scenes, end to end: the small grid's database, a test set of
# cluttered rooms, photographs, shadows and webcam effects, light and dark skin,
# and hand-free clips with the lighting changing and an object crossing. Fails
# when a condition's median mask IoU falls under 0.92 (the default extractor
# measured 0.945-0.975 on the tuning set; the paper's HSV one 0.65 on clutter and
# 0.79 on photographs), when a hand is missed in more than one of a condition's
# 24 frames (HSV misses 23 on clutter), when a hand-free frame gives a hand, or
# when placement detection picks a wrong flip.
set -euo pipefail
handdb=$1
handmatch=$2
grid=$3
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$handdb" build --grid "$grid" --out "$dir/db.h5" --quiet > /dev/null
"$handdb" testset --out "$dir/testset" --seed 2 --frames 12 --sets natural,handfree \
  --subjects base,large --conditions clutter,photo,shadow,webcam 2> /dev/null
"$handmatch" eval --db "$dir/db.h5" --testset "$dir/testset" --out "$dir/report" 2> /dev/null
python3 - "$dir/report/report.json" <<'PY'
import json, sys
groups = json.load(open(sys.argv[1]))["groups"]
failed = []
for condition in ("clutter", "photo", "shadow", "webcam"):
    g = groups[f"natural/condition={condition}"]
    if g["mask_iou_median"] < 0.92:
        failed.append(f"{condition}: median mask IoU {g['mask_iou_median']:.3f} < 0.92")
    if g["found"] < g["frames"] - 1:
        failed.append(f"{condition}: a hand in {g['found']} of {g['frames']} frames")
    if g["placements_wrong"] > 0:
        failed.append(f"{condition}: {g['placements_wrong']} wrong placements")
for name, g in groups.items():
    if name.startswith("handfree/") and g["false_hands"] > 0:
        failed.append(f"{name}: {g['false_hands']} false hands in {g['free_frames']} frames")
if failed:
    print("real_scene_test: " + "; ".join(failed))
    sys.exit(1)
print("real_scene_test: ok")
PY
