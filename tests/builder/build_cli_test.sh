#!/usr/bin/env bash
# The builder as a user runs it, on a grid big enough to take a few seconds:
#  1. a build killed with SIGKILL leaves no database, only its journal;
#  2. --resume continues from the finished blocks and gives the same bytes as an
#     uninterrupted build;
#  3. two shards built in parallel processes and merged give the same bytes too;
#  4. handdb diff says equal (exit 0) for those and different (exit 1) otherwise.
set -euo pipefail
handdb=$1
grid=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
export SOURCE_DATE_EPOCH=1700000000

"$handdb" build --grid "$grid" --out "$dir/full.h5" --quiet --block 64 > /dev/null

"$handdb" build --grid "$grid" --out "$dir/killed.h5" --block 64 --threads 1 2> "$dir/progress.txt" &
pid=$!
for _ in $(seq 100); do  # until some blocks are in the journal
  [ -f "$dir/killed.h5.journal" ] && [ "$(stat -c %s "$dir/killed.h5.journal")" -gt 100000 ] && break
  sleep 0.05
done
kill -9 "$pid"
wait "$pid" 2>/dev/null || true
[ ! -e "$dir/killed.h5" ] || { echo "a killed build left a database"; exit 1; }
[ -f "$dir/killed.h5.journal" ] || { echo "no journal after the kill"; exit 1; }
out=$("$handdb" build --grid "$grid" --out "$dir/killed.h5" --block 64 --resume --quiet)
echo "$out"
echo "$out" | grep -Eq "; [1-9][0-9]* resumed\)" || { echo "nothing was resumed"; exit 1; }
cmp "$dir/full.h5" "$dir/killed.h5"
[ ! -e "$dir/killed.h5.journal" ] || { echo "the journal was left behind"; exit 1; }

"$handdb" build --grid "$grid" --out "$dir/s0.h5" --shard 0/2 --threads 1 --quiet > /dev/null &
"$handdb" build --grid "$grid" --out "$dir/s1.h5" --shard 1/2 --threads 1 --quiet > /dev/null &
wait
"$handdb" merge --out "$dir/merged.h5" "$dir/s1.h5" "$dir/s0.h5"
cmp "$dir/full.h5" "$dir/merged.h5"
"$handdb" diff "$dir/full.h5" "$dir/merged.h5"
set +e
"$handdb" diff "$dir/full.h5" "$dir/s0.h5" > /dev/null
rc=$?
set -e
[ "$rc" -eq 1 ] || { echo "diff of different databases exited $rc, not 1"; exit 1; }
"$handdb" verify "$dir/merged.h5" --sample 20
echo "build_cli_test: ok"
