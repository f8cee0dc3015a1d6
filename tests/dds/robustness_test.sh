#!/usr/bin/env bash
# kill -9 of clients does not disturb the server; SIGTERM ends it cleanly:
# a final Status says finished, the report is written.
source "$(dirname "$0")/lib.sh"
start_server --speed 20 --report "$WORK/report.json"
# Subscribers that die mid-stream, three times over, on every kind of topic.
for round in 1 2 3; do
  for t in drone_state event plan status world map; do
    echo_topic $t >/dev/null &
    PIDS+=($!)
  done
  sleep 0.7
  for p in $(jobs -p); do [ "$p" = "$SERVER" ] || kill9 "$p"; done
done
# A reader that never takes (a dead-slow subscriber), kept alive.
"$BIN/autodrone-echo" --domain "$DOMAIN" event --count 1 >/dev/null &
PIDS+=($!)
t1=$(status_field sim_time)
sleep 1.5
t2=$(status_field sim_time)
awk -v a="$t1" -v b="$t2" 'BEGIN { exit !(b > a + 10) }' || fail "sim time went from $t1 to $t2 in 1.5 s at 20x"
order --to 70,20 --id after-kills >/dev/null || fail "an order after the kills was rejected"
server_alive || fail "the server died"

echo_topic status --timeout 20 >"$WORK/status.jsonl" &
PIDS+=($!)
sleep 1
kill -TERM "$SERVER"
rc=0; wait "$SERVER" || rc=$?
# Interrupted before the scenario's end: expect is not judged, and it says so.
[ $rc -eq 0 ] || fail "server exit code $rc after SIGTERM (expected 0): $(cat "$WORK/server.out")"
grep -q "interrupted by a signal: expect not judged" "$WORK/server.out" || fail "server did not report the interruption: $(cat "$WORK/server.out")"
[ -s "$WORK/report.json" ] || fail "no report written"
grep -q '"orders"' "$WORK/report.json" || fail "report incomplete"
grep -q '"interrupted": "a signal"' "$WORK/report.json" || fail "the report does not say it was interrupted"
grep -q '"expect_judged": false' "$WORK/report.json" || fail "the report judged an interrupted run"
wait_until 5 grep -q '"finished":true' "$WORK/status.jsonl" || fail "no final Status with finished=true"
echo PASS
