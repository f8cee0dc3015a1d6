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

"$BIN/autodrone-record" "$WORK/replayed.jsonl" --domain "$DOMAIN" --duration 6 &
REC=$!
PIDS+=("$REC")
sleep 0.5
"$BIN/autodrone-replay" "$WORK/live.jsonl" --domain "$DOMAIN" --speed 2 || fail "replay failed"
wait "$REC" || fail "second recorder failed"

# Compare per topic, without receive times (and without the clients' replies
# and requests, which the replayer does not send).
strip() { sed -E 's/,"t":[^,]*,/,/' "$1" | grep -v '"topic":"autodrone/reply"\|_request"' | tail -n +2; }
for topic in $(strip "$WORK/live.jsonl" | sed -E 's/.*"topic":"([^"]*)".*/\1/' | sort -u); do
  diff <(strip "$WORK/live.jsonl" | grep "\"topic\":\"$topic\"") <(strip "$WORK/replayed.jsonl" | grep "\"topic\":\"$topic\"") >/dev/null \
    || fail "topic $topic differs between the live and the replayed recording ($(strip "$WORK/live.jsonl" | grep -c "\"topic\":\"$topic\"") vs $(strip "$WORK/replayed.jsonl" | grep -c "\"topic\":\"$topic\"") samples)"
done
# A bad recording is refused with its line number, exit 2.
printf '{"autodrone_recording":1}\n{"t":0,"topic":"autodrone/status","sample":{"sim_time":"x"}}\n' >"$WORK/bad.jsonl"
rc=0; "$BIN/autodrone-replay" "$WORK/bad.jsonl" --domain "$DOMAIN" 2>"$WORK/bad.err" || rc=$?
[ $rc -eq 2 ] || fail "a bad recording exited $rc"
grep -q "bad.jsonl:2: sample.sim_time: expected a number" "$WORK/bad.err" || fail "unclear error: $(cat "$WORK/bad.err")"
echo PASS
