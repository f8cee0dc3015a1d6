#!/usr/bin/env bash
# kill -9 of a headless run with a journal, three times at random moments,
# each time resumed: the final event log and report equal those of a run that
# was never interrupted. A journal whose last record is cut (a crash
# mid-write) is read up to it and says so. A changed scenario or another seed
# cannot be resumed. Prints its random moments, so a failure can be replayed:
#   journal_kill_test.sh SERVER SOURCE_DIR WORK [RANDOM_SEED]
set -u
SERVER=$1 SRC=$2 WORK=$3
seed=${4:-$(date +%s)}
RANDOM=$seed
echo "random seed $seed"
rm -rf "$WORK" && mkdir -p "$WORK"
fail() { echo "FAIL: $*" >&2; exit 1; }
S=$WORK/city.yaml
cp "$SRC/scenarios/delivery/small-city.yaml" "$S"
"$SERVER" --scenario "$S" --no-dds --fast --until-done --quiet --events "$WORK/ref.jsonl" --report "$WORK/ref.json" >/dev/null || fail "the reference run"

# Paced at 200x: the run takes 6 s of wall time; three kills, each at most 1.6 s after its start, land inside it.
args=(--no-dds --speed 200 --until-done --quiet --events "$WORK/run.jsonl" --report "$WORK/run.json")
"$SERVER" --scenario "$S" --journal "$WORK/j.jsonl" "${args[@]}" >"$WORK/run0.out" 2>&1 &
pid=$!
for k in 1 2 3; do
  ms=$((200 + RANDOM % 1400))
  sleep "$(printf '0.%03d' "$ms")"
  kill -0 $pid 2>/dev/null || fail "run $((k - 1)) ended before its kill at +$ms ms"
  kill -9 $pid
  wait $pid 2>/dev/null
  echo "kill $k at +$ms ms: the journal has $(wc -l <"$WORK/j.jsonl") records"
  if [ $k -eq 2 ]; then
    # As if the crash came in the middle of writing a record.
    printf '{"step":999999999,"client":"c","req' >>"$WORK/j.jsonl"
  fi
  "$SERVER" --resume "$WORK/j.jsonl" "${args[@]}" >"$WORK/run$k.out" 2>&1 &
  pid=$!
done
wait $pid || fail "the last resumed run: $(cat "$WORK/run3.out")"
# A kill may land while a resumed run still replays the journal (under a
# sanitizer on a loaded machine its start can take a second): then that run
# has not said it resumed yet, and the next one resumes from the same place.
# The last run always gets that far.
grep -q "resumed .*j.jsonl at t = " "$WORK/run3.out" || fail "no resume line: $(cat "$WORK/run3.out")"
# The cut record is named by the first run that reads the journal after it
# was cut (run 2, or run 3 if run 2 was killed before it read it).
grep -q "j.jsonl: line [0-9]* is cut (35 bytes after byte [0-9]*): read up to the last whole record" "$WORK/run2.out" "$WORK/run3.out" ||
  fail "the cut record was not named: $(cat "$WORK/run2.out" "$WORK/run3.out")"
cmp -s "$WORK/ref.jsonl" "$WORK/run.jsonl" || fail "the event log after three kills differs from the uninterrupted one"
for f in delivered rejected orders collisions separation_losses failures; do
  a=$(grep -o "\"$f\": [0-9]*" "$WORK/ref.json" | head -1) b=$(grep -o "\"$f\": [0-9]*" "$WORK/run.json" | head -1)
  [ "$a" = "$b" ] || fail "$f: $a uninterrupted, $b after the kills"
done
grep -q '"resumed": {' "$WORK/run.json" || fail "the report does not say it was resumed"

# What cannot be resumed.
echo "# changed" >>"$S"
rc=0; "$SERVER" --resume "$WORK/j.jsonl" --no-dds --fast >"$WORK/changed.out" 2>&1 || rc=$?
[ $rc -eq 2 ] && grep -q "city.yaml: not the scenario .*j.jsonl was written for" "$WORK/changed.out" || fail "a changed scenario: exit $rc: $(cat "$WORK/changed.out")"
cp "$SRC/scenarios/delivery/small-city.yaml" "$S"
rc=0; "$SERVER" --resume "$WORK/j.jsonl" --no-dds --fast --seed 99 >"$WORK/seed.out" 2>&1 || rc=$?
[ $rc -eq 2 ] && grep -q "the journal's run used seed 7" "$WORK/seed.out" || fail "another seed: exit $rc: $(cat "$WORK/seed.out")"
rc=0; "$SERVER" --scenario "$S" --no-dds --fast --journal "$WORK/no/such/dir/j.jsonl" >"$WORK/nodir.out" 2>&1 || rc=$?
[ $rc -eq 2 ] && grep -q "journal: .*no/such/dir/j.jsonl: cannot write" "$WORK/nodir.out" || fail "an unwritable journal: exit $rc: $(cat "$WORK/nodir.out")"
rc=0; "$SERVER" --resume "$WORK/j.jsonl" --journal "$WORK/other.jsonl" --no-dds >"$WORK/two.out" 2>&1 || rc=$?
[ $rc -eq 2 ] || fail "--resume with another --journal: exit $rc"
echo "journal kill: three kill -9, the same event log as the uninterrupted run"
