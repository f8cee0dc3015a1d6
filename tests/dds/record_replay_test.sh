#!/usr/bin/env bash
# Record the live server, then replay the recording to a second recorder:
# both recordings hold the same samples in the same order on every topic.
source "$(dirname "$0")/lib.sh"
start_server --speed 20
order --to 80,20 --id rec >/dev/null || fail "order rejected"
"$BIN/autodrone-record" "$WORK/live.jsonl" --domain "$DOMAIN" --duration 3 || fail "recorder failed"
ctl stop >/dev/null
wait "$SERVER" || true
grep -q '"topic":"autodrone/world"' "$WORK/live.jsonl" || fail "the recording lacks World"
grep -q '"topic":"autodrone/drone_state"' "$WORK/live.jsonl" || fail "the recording lacks DroneState"

# record_in_background FILE: a 6 s recorder; its pid in REC.
record_in_background() {
  "$BIN/autodrone-record" "$1" --domain "$DOMAIN" --duration 6 &
  REC=$!
  PIDS+=("$REC")
}
record_in_background "$WORK/replayed.mcap"
REC_MCAP=$REC
record_in_background "$WORK/replayed.jsonl"
sleep 0.5
"$BIN/autodrone-replay" "$WORK/live.jsonl" --domain "$DOMAIN" --speed 2 || fail "replay failed"
wait "$REC" || fail "second recorder failed"
wait "$REC_MCAP" || fail "the MCAP recorder failed"

# Compare per topic, without receive times (and without the clients' replies
# and requests, which the replayer does not send).
strip() { sed -E 's/,"t":[^,]*,/,/' "$1" | grep -v '"topic":"autodrone/reply"\|_request"' | tail -n +2; }
for topic in $(strip "$WORK/live.jsonl" | sed -E 's/.*"topic":"([^"]*)".*/\1/' | sort -u); do
  diff <(strip "$WORK/live.jsonl" | grep "\"topic\":\"$topic\"") <(strip "$WORK/replayed.jsonl" | grep "\"topic\":\"$topic\"") >/dev/null \
    || fail "topic $topic differs between the live and the replayed recording ($(strip "$WORK/live.jsonl" | grep -c "\"topic\":\"$topic\"") vs $(strip "$WORK/replayed.jsonl" | grep -c "\"topic\":\"$topic\"") samples)"
done
# The same samples through MCAP: read by Foxglove's libraries (CRCs, index,
# ros2msg schemas, CDR), then replayed (CDR decoded again) into a JSON-lines
# recording that must equal the live one.
JS=$(cd "$HERE/../js" && pwd)
[ -d "$JS/node_modules/@mcap/core" ] || fail "@mcap/core is missing: run npm ci in tests/js (tools/autodrone.sh test does)"
node "$JS/mcap_test.mjs" "$WORK/replayed.mcap" /map /drones/poses /clock /autodrone/world /autodrone/drone_state /autodrone/event \
  >"$WORK/mcap-counts.json" || fail "Foxglove's readers refused the MCAP recording"
record_in_background "$WORK/from-mcap.jsonl"
sleep 0.5
"$BIN/autodrone-replay" "$WORK/replayed.mcap" --domain "$DOMAIN" --speed 2 || fail "replay of the MCAP recording failed"
wait "$REC" || fail "the recorder of the MCAP replay failed"
for topic in $(strip "$WORK/live.jsonl" | sed -E 's/.*"topic":"([^"]*)".*/\1/' | sort -u); do
  diff <(strip "$WORK/live.jsonl" | grep "\"topic\":\"$topic\"") <(strip "$WORK/from-mcap.jsonl" | grep "\"topic\":\"$topic\"") >/dev/null \
    || fail "topic $topic differs after a trip through MCAP ($(strip "$WORK/live.jsonl" | grep -c "\"topic\":\"$topic\"") vs $(strip "$WORK/from-mcap.jsonl" | grep -c "\"topic\":\"$topic\"") samples)"
done
# Both recordings draw as pictures of the run, the same tracks in each.
"$BIN/autodrone-render" "$WORK/replayed.mcap" --svg "$WORK/from-mcap.svg" --png "$WORK/from-mcap.png" 2>"$WORK/render-mcap.err" \
  || fail "autodrone-render refused the MCAP recording: $(cat "$WORK/render-mcap.err")"
"$BIN/autodrone-render" "$WORK/live.jsonl" --svg "$WORK/live.svg" 2>"$WORK/render-jsonl.err" || fail "autodrone-render refused the JSON-lines recording"
grep -q "3 tracks" "$WORK/render-mcap.err" || fail "the MCAP picture lacks the three drones' tracks: $(cat "$WORK/render-mcap.err")"
[ "$(sed 's/ ->.*//' "$WORK/render-mcap.err")" = "$(sed 's/ ->.*//' "$WORK/render-jsonl.err")" ] || fail "the two recordings draw differently"
# A cut MCAP file (a recorder killed mid-write) is refused, naming what is wrong.
head -c 5000 "$WORK/replayed.mcap" >"$WORK/cut.mcap"
rc=0; "$BIN/autodrone-replay" "$WORK/cut.mcap" --domain "$DOMAIN" 2>"$WORK/cut.err" || rc=$?
[ $rc -eq 2 ] || fail "a cut MCAP file exited $rc"
grep -q "cut.mcap: at byte .*: no magic at its end" "$WORK/cut.err" || fail "unclear error for a cut MCAP file: $(cat "$WORK/cut.err")"
# A bad recording is refused with its line number, exit 2.
printf '{"autodrone_recording":1}\n{"t":0,"topic":"autodrone/status","sample":{"sim_time":"x"}}\n' >"$WORK/bad.jsonl"
rc=0; "$BIN/autodrone-replay" "$WORK/bad.jsonl" --domain "$DOMAIN" 2>"$WORK/bad.err" || rc=$?
[ $rc -eq 2 ] || fail "a bad recording exited $rc"
grep -q "bad.jsonl:2: sample.sim_time: expected a number" "$WORK/bad.err" || fail "unclear error: $(cat "$WORK/bad.err")"
echo PASS
