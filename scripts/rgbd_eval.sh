#!/usr/bin/env bash
# The RGB-D front end's evaluation table (the paper's Table 2 and 3 layout):
# renders one clip per motion family x lighting x skin tone (handdb rgbd-clip)
# on test seeds, runs `handmatch rgbd-eval` on each with the default adaptive
# skin model and with the paper's rules, and writes OUT/results.jsonl and
# OUT/table.md. Resumable: a clip already complete (its associations.txt
# written) is not rendered again.
#   scripts/rgbd_eval.sh OUT [FRAMES=100] [FIRST_SEED=2001]
set -euo pipefail
out=${1:?usage: rgbd_eval.sh OUT [FRAMES] [FIRST_SEED]}
frames=${2:-100}
seed=${3:-2001}
bin=${HANDPOSE_BIN:-$(cd "$(dirname "$0")/.." && pwd)/build/bin}
mkdir -p "$out"
results="$out/results.jsonl"
: > "$results.partial"
n=0
for tone in light medium dark; do
  for lighting in artificial mixed; do
    for motion in yaw pitch roll flex; do
      clip="$out/${motion}_${lighting}_${tone}"
      n=$((n + 1))
      if [ ! -s "$clip/associations.txt" ]; then
        echo "rgbd_eval: clip $n/24 $motion $lighting $tone (seed $seed)" >&2
        "$bin/handdb" rgbd-clip --out "$clip" --frames "$frames" --motion "$motion" \
          --lighting "$lighting" --skin "$tone" --seed "$seed" > /dev/null 2>&1
      fi
      for skin in adaptive paper; do
        "$bin/handmatch" rgbd-eval --input "$clip" --skin "$skin" --json |
          sed "s/^{/{\"motion\":\"$motion\",\"lighting\":\"$lighting\",\"tone\":\"$tone\",/" \
          >> "$results.partial"
      done
      seed=$((seed + 1))
    done
  done
done
mv "$results.partial" "$results"
python3 - "$results" > "$out/table.md.partial" <<'PY'
import json, statistics, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
def fmt(r):
    return "%.0f / %.0f / %.0f" % (r["five"], r["four"], r["three"])
print("| motion | lighting | skin | adaptive: 5 / 4 / 3 fingers (%) | paper's rules: 5 / 4 / 3 (%) | tip error median (mm) | ms a frame |")
print("|---|---|---|---|---|---|---|")
for a in rows:
    if a["skin"] != "adaptive":
        continue
    p = next(r for r in rows if r["skin"] == "paper" and r["input"] == a["input"])
    print("| %s | %s | %s | %s | %s | %.1f | %.1f +/- %.1f |" % (
        a["motion"], a["lighting"], a["tone"], fmt(a), fmt(p), a["tip_error_median_mm"],
        a["ms_mean"], a["ms_sd"]))
for skin in ("adaptive", "paper"):
    sel = [r for r in rows if r["skin"] == skin]
    print("\n%s, mean of %d clips: %.1f / %.1f / %.1f %%; per tone (5 fingers): %s; tip error median of medians %.1f mm; %.1f ms a frame" % (
        skin, len(sel), statistics.mean(r["five"] for r in sel), statistics.mean(r["four"] for r in sel),
        statistics.mean(r["three"] for r in sel),
        ", ".join("%s %.1f" % (t, statistics.mean(r["five"] for r in sel if r["tone"] == t)) for t in ("light", "medium", "dark")),
        statistics.median(r["tip_error_median_mm"] for r in sel if r["tip_error_median_mm"] == r["tip_error_median_mm"]),
        statistics.mean(r["ms_mean"] for r in sel)))
PY
mv "$out/table.md.partial" "$out/table.md"
cat "$out/table.md"
