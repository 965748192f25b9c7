#!/usr/bin/env bash
# The evaluation in small: the small grid's database, a 68-frame synergy set (the
# headline: natural motion out of the database's prior) and a 68-frame natural
# set (two subjects, nominal and noisy), the whole pipeline from pixels. Fails
# when the headline's finger error exceeds a bound about 30% above the measured
# runs (room for platform differences), when the synergy set is not the
# headline, or when the report is incomplete.
set -euo pipefail
handdb=$1
handmatch=$2
grid=$3
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$handdb" build --grid "$grid" --out "$dir/db.h5" --quiet > /dev/null
"$handdb" testset --out "$dir/testset" --seed 2 --frames 17 --sets synergy,natural \
  --subjects base,small --conditions nominal,noisy 2> /dev/null
"$handmatch" eval --db "$dir/db.h5" --testset "$dir/testset" --out "$dir/report" \
  --max-finger-mae 16 2> /dev/null > "$dir/summary.txt"
grep -q "^headline (natural motion out of the database's prior)" "$dir/summary.txt" || {
  echo "eval_ci_test: the synergy set is not the headline"; exit 1; }
for f in report.md report.json errors_synergy.png errors_natural.png angles_over_time.png; do
  [ -s "$dir/report/$f" ] || { echo "eval_ci_test: $f missing"; exit 1; }
done
grep -q "Index PIP" "$dir/report/report.md"
grep -q "oracle MAE" "$dir/report/report.md"
echo "eval_ci_test: ok"
