#!/usr/bin/env bash
# Faults, with real processes: a subscriber that never reads, 1 000
# participants joining and leaving, a flood of malformed requests (NaN and
# infinities, 1 MB strings, polygons of 100 000 points, unknown commands),
# samples of wrong types on the request topics, then SIGTERM in the middle of
# a run. The server keeps running (its descriptors and memory bounded, every
# malformed request refused with a reason, good orders delivered) and then
# stops cleanly with its report.
#   faults_test.sh BIN_DIR DOMAIN WORK FAULT_CLIENT WRONG_TYPES_CLIENT
source "$(dirname "$0")/lib.sh"
FAULT=$4 WRONG=$5
# Under ASan freed memory waits in a quarantine (256 MB by default) before it
# is reused: a small one, so that the resident-memory bound measures the server.
export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}quarantine_size_mb=4:thread_local_quarantine_size_kb=64"
start_server --speed 20 --report "$WORK/report.json"
fds() { ls "/proc/$SERVER/fd" | wc -l; }
rss_kb() { awk '/^VmRSS/ {print $2}' "/proc/$SERVER/status"; }
"$FAULT" "$DOMAIN" stall 600 >"$WORK/stall.out" 2>&1 &
PIDS+=($!)
order --to 80,20 --id good-1 >/dev/null || fail "a good order before the faults was refused"
sleep 1
fd0=$(fds) rss0=$(rss_kb)
"$FAULT" "$DOMAIN" churn 1000 >"$WORK/churn.out" 2>&1 || fail "churn: $(cat "$WORK/churn.out")"
cat "$WORK/churn.out"
"$FAULT" "$DOMAIN" flood 300 >"$WORK/flood.out" 2>&1 || fail "flood: $(cat "$WORK/flood.out")"
cat "$WORK/flood.out"
"$WRONG" "$DOMAIN" 3 >"$WORK/wrong.out" 2>&1 || fail "wrong types: $(cat "$WORK/wrong.out")"
cat "$WORK/wrong.out"
server_alive || fail "the server died: $(tail -5 "$WORK/server.out")"
sleep 2
fd1=$(fds) rss1=$(rss_kb)
echo "server: $fd0 -> $fd1 file descriptors, $((rss0 / 1024)) -> $((rss1 / 1024)) MB resident"
[ "$fd1" -le $((fd0 + 4)) ] || fail "file descriptors grew from $fd0 to $fd1"
[ "$rss1" -le $((rss0 + 150 * 1024)) ] || fail "resident memory grew from $((rss0 / 1024)) to $((rss1 / 1024)) MB"
order --to 20,80 --id good-2 >/dev/null || fail "a good order after the faults was refused"
wait_until 60 bash -c "[ \"\$('$BIN/autodrone-echo' status --domain $DOMAIN --count 1 --timeout 5 | sed -E 's/.*\"delivered\":([0-9]*).*/\\1/')\" = 2 ]" ||
  fail "the two good orders were not delivered: $(status_field delivered)"
grep -q '"orders":2,' <<<"$("$BIN/autodrone-echo" status --domain "$DOMAIN" --count 1 --timeout 5)" || fail "a malformed sample became an order"
# SIGTERM while it runs: a clean stop, the report written and marked interrupted.
kill -TERM "$SERVER"
rc=0; wait "$SERVER" || rc=$?
[ $rc -eq 0 ] || fail "SIGTERM: exit $rc: $(tail -3 "$WORK/server.out")"
grep -q '"interrupted": "a signal"' "$WORK/report.json" || fail "the report does not say it was interrupted"
grep -q '"delivered": 2,' "$WORK/report.json" || fail "the report lost a delivery"
echo PASS
