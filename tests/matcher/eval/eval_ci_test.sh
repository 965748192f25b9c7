#!/usr/bin/env bash
# The evaluation in small: the small grid's database, a 68-frame natural test set
# (two subjects, nominal and noisy), the whole pipeline from pixels. Fails when the
# natural set's finger error exceeds a bound set from the measured runs (12.1
# degrees on this set, 13.0 on the 540-frame natural set with the same database;
# the bound leaves 30% for platform differences), or when the report is incomplete.
set -euo pipefail
handdb=$1
handmatch=$2
grid=$3
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$handdb" build --grid "$grid" --out "$dir/db.h5" --quiet > /dev/null
"$handdb" testset --out "$dir/testset" --seed 2 --frames 17 --sets natural --subjects base,small \
  --conditions nominal,noisy 2> /dev/null
"$handmatch" eval --db "$dir/db.h5" --testset "$dir/testset" --out "$dir/report" \
  --max-finger-mae 16 2> /dev/null
for f in report.md report.json errors_natural.png angles_over_time.png; do
  [ -s "$dir/report/$f" ] || { echo "eval_ci_test: $f missing"; exit 1; }
done
grep -q "Index PIP" "$dir/report/report.md"
echo "eval_ci_test: ok"
