# Shared by the shell tests: source it after setting `dir` (a scratch folder)
# and `test_name`.

fail() { echo "$test_name: $*"; exit 1; }

# expect CODE MESSAGE COMMAND...: the command exits with CODE and prints exactly
# one line on stderr, containing MESSAGE (docs/exit-codes.md).
expect() {
  local code=$1 want=$2
  shift 2
  set +e
  "$@" > "$dir/out.txt" 2> "$dir/e.txt"
  local rc=$?
  set -e
  [ "$rc" -eq "$code" ] || fail "exit $rc, not $code, for: $* ($(cat "$dir/e.txt"))"
  [ "$(wc -l < "$dir/e.txt")" -eq 1 ] || fail "not one line for $*: $(cat "$dir/e.txt")"
  grep -q -- "$want" "$dir/e.txt" || fail "no '$want' in: $(cat "$dir/e.txt")"
}
