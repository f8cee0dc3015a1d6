#!/usr/bin/env bash
# A run that a signal ends before the scenario's end does not judge expect:
# it exits 0, and its report and last line say it was interrupted. The same
# scenario run to its end judges expect: (and here fails it: exit 1).
set -u
SERVER=$1
WORK=$2
mkdir -p "$WORK"
fail() { echo "FAIL: $*" >&2; exit 1; }
cat >"$WORK/long.yaml" <<'YAML'
world: {cell: 2}
end_time: 100000
map:
  rows: |
    ..........
bases:
  - {position: [1, 1]}
orders:
  - {id: a, to: [15, 1]}
expect: {min_delivered: 5}
YAML
for sig in INT TERM; do
  "$SERVER" --scenario "$WORK/long.yaml" --no-dds --speed 1 --quiet --report "$WORK/$sig.json" >"$WORK/$sig.out" 2>&1 &
  pid=$!
  sleep 1
  kill -"$sig" "$pid"
  rc=0; wait "$pid" || rc=$?
  [ $rc -eq 0 ] || fail "SIG$sig: exit $rc, expected 0: $(cat "$WORK/$sig.out")"
  grep -q "interrupted by a signal: expect not judged" "$WORK/$sig.out" || fail "SIG$sig: the last line does not say so: $(cat "$WORK/$sig.out")"
  grep -q "expect failed" "$WORK/$sig.out" && fail "SIG$sig: an interrupted run judged expect:"
  grep -q '"interrupted": "a signal"' "$WORK/$sig.json" || fail "SIG$sig: the report does not say it was interrupted"
  grep -q '"expect_judged": false' "$WORK/$sig.json" || fail "SIG$sig: the report says expect: was judged"
done
rc=0
"$SERVER" --scenario "$WORK/long.yaml" --no-dds --fast --until-done --quiet --report "$WORK/whole.json" >"$WORK/whole.out" 2>&1 || rc=$?
[ $rc -eq 1 ] || fail "a whole run with an unmet expect: exited $rc, expected 1: $(cat "$WORK/whole.out")"
grep -q "expect failed: min_delivered" "$WORK/whole.out" || fail "the whole run did not report the unmet expect:"
grep -q '"interrupted": null' "$WORK/whole.json" || fail "a whole run's report says it was interrupted"
echo PASS
