#!/usr/bin/env bash
# Builder throughput: renders and entries per second with 1 and with all threads,
# on about 20,000 entries of the paper grid (shard 0 of 38, and shard 19 of 38 for
# a second region of the grid), and the full paper grid extrapolated from them.
#   scripts/bench_build.sh [GRID]
set -euo pipefail
cd "$(dirname "$0")/.."
grid=${1:-models/grids/paper.yaml}
handdb=build/bin/handdb
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
total=$("$handdb" grid "$grid" | awk '$1 == "total" {print $2}')
cores=$(nproc)
run() {  # threads shard -> "entries seconds peak_kb bytes"
  local threads=$1 shard=$2 out="$dir/bench-$1-${2%/*}.h5"
  /usr/bin/time -f "%M" -o "$dir/rss" "$handdb" build --grid "$grid" --out "$out" \
    --shard "$shard" --threads "$threads" --quiet > "$dir/log"
  local entries seconds
  entries=$(sed -E 's/.*: ([0-9]+) entries \(.*/\1/' "$dir/log")
  seconds=$(sed -E 's/.* in ([0-9.]+) s,.*/\1/' "$dir/log")
  echo "$entries $seconds $(cat "$dir/rss") $(stat -c %s "$out")"
  rm -f "$out"
}
echo "grid $grid: $total entries; $cores cores"
printf "%-8s %-7s %8s %9s %10s %10s %9s\n" threads shard entries seconds entries/s renders/s peak_MB
declare -A rate
for threads in 1 "$cores"; do
  for shard in 0/38 19/38; do
    read -r entries seconds rss bytes < <(run "$threads" "$shard")
    r=$(awk -v e="$entries" -v s="$seconds" 'BEGIN {printf "%.0f", e / s}')
    rate[$threads]=$(( ${rate[$threads]:-0} + r ))
    printf "%-8s %-7s %8s %9s %10s %10s %9.0f\n" "$threads" "$shard" "$entries" "$seconds" "$r" \
      "$((2 * r))" "$(awk -v k="$rss" 'BEGIN {print k / 1024}')"
    size_per_entry=$(awk -v b="$bytes" -v e="$entries" 'BEGIN {print b / e}')
  done
done
one=$(( ${rate[1]} / 2 )); all=$(( ${rate[$cores]} / 2 ))
awk -v one="$one" -v all="$all" -v total="$total" -v c="$cores" -v spe="$size_per_entry" 'BEGIN {
  printf "mean entries/s: 1 thread %d, %d threads %d (%.2fx)\n", one, c, all, all / one
  # The proportion index has a fixed part (2 cameras x (64^3 + 2) bucket starts x 4 bytes).
  fixed = 2 * (64 * 64 * 64 + 2) * 4
  printf "full grid (%d entries) extrapolated: %.1f min with %d threads, %.0f min with 1; file %.0f MB\n",
         total, total / all / 60, c, total / one / 60, ((spe * 20301 - fixed) / 20301 * total + fixed) / 1e6
}'
