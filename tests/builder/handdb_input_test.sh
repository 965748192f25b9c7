#!/usr/bin/env bash
# handdb and the database on everything that can go wrong (docs/exit-codes.md):
#  - damage inside the datasets: verify reports it (exit 1), every reader refuses
#    it (exit 2), naming the dataset;
#  - verify of an untouched database re-renders every entry bit for bit;
#  - a damaged journal block is rendered again on --resume, never merged;
#  - a full disk: one line, exit 3, the journal kept, --resume finishes it;
#  - --out a folder or an unwritable place: refused before rendering;
#  - grids of more poses than the limit, or too many stages: one line naming the line;
#  - a database open in a matcher: builds and merges refuse to replace it, and a
#    truncation under the running matcher is one line, exit 2;
#  - a pose out of range: refused.
set -euo pipefail
handdb=$1
handmatch=$2
grid=$3
dir=$(mktemp -d)
cleanup() {
  kill "${matcher_pid:-}" 2> /dev/null || true
  mountpoint -q "$dir/full" 2> /dev/null && umount "$dir/full"
  rm -rf "$dir"
}
trap cleanup EXIT
test_name=handdb_input_test
source "$(dirname "$0")/../test_lib.sh"
export SOURCE_DATE_EPOCH=1700000000

flip() {  # file offset: flips the lowest bit of one byte in place
  python3 -c "
import sys
with open(sys.argv[1], 'r+b') as f:
    f.seek(int(sys.argv[2])); b = f.read(1); f.seek(int(sys.argv[2])); f.write(bytes([b[0] ^ 1]))
" "$1" "$2"
}
offset_of() {  # database dataset: the file offset of the dataset's first byte
  "$handdb" inspect "$1" --layout | awk -v d="$2" '$1 == d { print $2 }'
}

"$handdb" build --grid "$grid" --out "$dir/db.h5" --quiet --block 256 > /dev/null
"$handdb" clip --out "$dir/clip" --frames 20 --seed 3 > /dev/null

# verify: every entry re-rendered gives the stored features exactly.
"$handdb" verify "$dir/db.h5" --all > "$dir/verify.txt" || fail "verify --all: $(cat "$dir/verify.txt")"
grep -q "re-rendered 3440 distinct entries of .*: 0 views differ" "$dir/verify.txt" \
  || fail "verify: $(cat "$dir/verify.txt")"

# Damage inside each kind of dataset: verify reports it, readers refuse it.
for dataset in /angles /camera1/cells /camera0/status /index/camera1/order; do
  cp "$dir/db.h5" "$dir/bad.h5"
  flip "$dir/bad.h5" $(( $(offset_of "$dir/db.h5" "$dataset") + 1000 ))
  set +e
  "$handdb" verify "$dir/bad.h5" --sample 5 > "$dir/v.txt"
  rc=$?
  set -e
  [ "$rc" -eq 1 ] && grep -q "dataset $dataset: checksum .* (the data is damaged)" "$dir/v.txt" \
    || fail "verify of damaged $dataset: rc $rc, $(cat "$dir/v.txt")"
  expect 2 "bad.h5: dataset $dataset: checksum" "$handdb" inspect "$dir/bad.h5"
  expect 2 "bad.h5: dataset $dataset: checksum" "$handmatch" run --db "$dir/bad.h5" \
    --cam0 "$dir/clip/cam0.avi" --cam1 "$dir/clip/cam1.avi" --out "$dir/bad.jsonl"
  [ ! -s "$dir/bad.jsonl" ] || fail "a damaged database gave results"
  "$handmatch" run --db "$dir/bad.h5" --no-verify --cam0 "$dir/clip/cam0.avi" \
    --cam1 "$dir/clip/cam1.avi" --out "$dir/trusted.jsonl" 2> /dev/null \
    || [ "$dataset" = /index/camera1/order ] || fail "--no-verify did not run on $dataset"
done

# A damaged journal block is rendered again on --resume; the result is the
# same bytes as an undamaged build.
"$handdb" build --grid "$grid" --out "$dir/j.h5" --block 256 --threads 1 --quiet > /dev/null &
pid=$!
for _ in $(seq 200); do
  [ -f "$dir/j.h5.journal" ] && [ "$(stat -c %s "$dir/j.h5.journal")" -gt 400000 ] && break
  sleep 0.02
done
kill -9 "$pid"; wait "$pid" 2> /dev/null || true
flip "$dir/j.h5.journal" 70000  # inside the second block
"$handdb" build --grid "$grid" --out "$dir/j.h5" --block 256 --resume --quiet > "$dir/j.txt" 2> "$dir/j.err"
grep -q "j.h5.journal was damaged from entry 256 on; those entries were rendered again" "$dir/j.err" \
  || fail "damaged journal: $(cat "$dir/j.err")"
grep -q "; 256 resumed)" "$dir/j.txt" || fail "damaged journal: $(cat "$dir/j.txt")"
cmp "$dir/db.h5" "$dir/j.h5" || fail "a resumed build with a damaged block differs"

# Where the output cannot go.
mkdir "$dir/folder.h5"
expect 2 "folder.h5: is a folder" "$handdb" build --grid "$grid" --out "$dir/folder.h5" --quiet
expect 2 "does not exist" "$handdb" build --grid "$grid" --out "$dir/no/such/db.h5" --quiet
[ ! -e "$dir/folder.h5.journal" ] || fail "a refused build left a journal"

# A full disk: a file-size limit (no root needed), and a real small tmpfs when
# we may mount one. One line, exit 3, no partial file, the journal kept.
set +e
(trap '' XFSZ; ulimit -f 1500; exec "$handdb" build --grid "$grid" --out "$dir/lim.h5" --quiet) \
  2> "$dir/lim.err"
rc=$?
set -e
[ "$rc" -eq 3 ] && [ "$(wc -l < "$dir/lim.err")" -eq 1 ] && grep -q "the disk is full" "$dir/lim.err" \
  || fail "file size limit: rc $rc, $(cat "$dir/lim.err")"
[ ! -e "$dir/lim.h5" ] && [ ! -e "$dir/lim.h5.partial" ] && [ -e "$dir/lim.h5.journal" ] \
  || fail "file size limit: $(ls "$dir")"
"$handdb" build --grid "$grid" --out "$dir/lim.h5" --resume --quiet > /dev/null
cmp "$dir/db.h5" "$dir/lim.h5" || fail "resumed after a full disk: different bytes"
mkdir "$dir/full"
if mount -t tmpfs -o size=2m tmpfs "$dir/full" 2> /dev/null; then
  expect 3 "the disk is too full: the database needs" \
    "$handdb" build --grid "$grid" --out "$dir/full/db.h5" --quiet
  [ -z "$(ls "$dir/full")" ] || fail "a full disk left files: $(ls "$dir/full")"
  umount "$dir/full"
fi

# Grids of more poses than the limit.
cat > "$dir/huge.yaml" << 'YAML'
patterns:
  - {name: a, sample: natural, count: 9223372036854775807}
  - {name: b, sample: natural, count: 9223372036854775807}
  - {name: c, sample: natural, count: 3}
YAML
expect 2 "huge.yaml: line 2: pattern 'a' has more than 100000000 poses" "$handdb" grid "$dir/huge.yaml"
cat > "$dir/wide.yaml" << 'YAML'
patterns:
  - name: wide
    axes:
      - {index_pip_flexion: {from: 0, to: 90, stages: 2000000000}}
YAML
expect 2 "wide.yaml: line 4: 2000000000 stages are more than" "$handdb" build --grid "$dir/wide.yaml" \
  --out "$dir/wide.h5"
cat > "$dir/product.yaml" << 'YAML'
patterns:
  - name: product
    axes:
      - {index_pip_flexion: {from: 0, to: 90, stages: 100000}}
      - {middle_pip_flexion: {from: 0, to: 90, stages: 100000}}
      - {ring_pip_flexion: {from: 0, to: 90, stages: 100000}}
      - {little_pip_flexion: {from: 0, to: 90, stages: 100000}}
YAML
expect 2 "product.yaml: line 5: pattern 'product' yields more than 100000000 poses" \
  "$handdb" grid "$dir/product.yaml"
"$handdb" grid "$dir/product.yaml" --max-poses 4294967295 > /dev/null 2>&1 \
  && fail "a grid of 10^20 poses was accepted"

# A database open in a running matcher: not replaced in place; truncated under it: one line.
"$handdb" clip --out "$dir/long" --frames 300 --seed 4 > /dev/null
cp "$dir/db.h5" "$dir/live.h5"
"$handdb" build --grid "$grid" --out "$dir/s0.h5" --shard 0/2 --quiet > /dev/null
"$handdb" build --grid "$grid" --out "$dir/s1.h5" --shard 1/2 --quiet > /dev/null
"$handmatch" run --db "$dir/live.h5" --cam0 "$dir/long/cam0.avi" --cam1 "$dir/long/cam1.avi" \
  --realtime --out "$dir/live.jsonl" 2> "$dir/live.err" &
matcher_pid=$!
for _ in $(seq 100); do [ -s "$dir/live.jsonl" ] && break; sleep 0.05; done
expect 2 "live.h5: is open in a running program" "$handdb" build --grid "$grid" --out "$dir/live.h5" --quiet
expect 2 "live.h5: is open in a running program" "$handdb" merge --out "$dir/live.h5" \
  "$dir/s0.h5" "$dir/s1.h5"
truncate -s 100000 "$dir/live.h5"
set +e
wait "$matcher_pid"
rc=$?
set -e
matcher_pid=
[ "$rc" -eq 2 ] && tail -1 "$dir/live.err" | grep -q "live.h5: the database file was" \
  || fail "truncated under the matcher: rc $rc, $(tail -2 "$dir/live.err")"

expect 2 "index_pip_flexion = 600 is outside its range" "$handdb" render --pose index_pip_flexion=600 \
  --out "$dir/x.png"
echo "handdb_input_test: ok"
