#!/usr/bin/env bash
# A full disk, on a 4 MB tmpfs of the test's own: the report and the event
# log are never passed off as whole (exit 2, the old report kept, no
# temporary file left); a journal that cannot be written refuses requests
# with the reason, holds the run, and takes them again once there is room,
# and the journal it leaves resumes. Needs root (mount).
source "$(dirname "$0")/lib.sh"
if [ "$(id -u)" -ne 0 ]; then echo "SKIP: mounting a small tmpfs needs root"; exit 77; fi
FULL=$WORK/full
mkdir -p "$FULL"
mountpoint -q "$FULL" && umount "$FULL"
mount -t tmpfs -o size=4m tmpfs "$FULL" || { echo "SKIP: cannot mount a tmpfs here"; exit 77; }
trap 'cleanup; umount "$FULL" 2>/dev/null || true' EXIT
SMALL=$(cd "$HERE/../.." && pwd)/scenarios/delivery/small-city.yaml
fill() { dd if=/dev/zero of="$FULL/fill-$1" bs=64k count=128 2>/dev/null || true; }

# The report: the old one stays, nothing half-written appears.
echo '{"old": true}' >"$FULL/report.json"
fill report
rc=0; "$BIN/autodrone-server" --scenario "$SMALL" --no-dds --fast --until-done --quiet --report "$FULL/report.json" >"$WORK/report.out" 2>&1 || rc=$?
[ $rc -eq 2 ] || fail "a report on a full disk: exit $rc: $(cat "$WORK/report.out")"
grep -q "report.json: cannot write the report (No space left on device): none written" "$WORK/report.out" || fail "no clear error: $(cat "$WORK/report.out")"
[ "$(cat "$FULL/report.json")" = '{"old": true}' ] || fail "the old report was replaced by a part of the new one"
[ ! -e "$FULL/report.json.tmp" ] || fail "a temporary report was left"
# The event log: said to be cut, exit 2, and the report (elsewhere) says so too.
rc=0; "$BIN/autodrone-server" --scenario "$SMALL" --no-dds --fast --until-done --quiet --events "$FULL/events.jsonl" --report "$WORK/r2.json" \
  >"$WORK/events.out" 2>&1 || rc=$?
[ $rc -eq 2 ] && grep -q "events.jsonl: cannot write the event log (No space left on device): it is cut" "$WORK/events.out" ||
  fail "an event log on a full disk: exit $rc: $(cat "$WORK/events.out")"
grep -q '"events_cut": true' "$WORK/r2.json" || fail "the report does not say the event log is cut"
rm -f "$FULL"/*

# The journal: an order while it cannot be written is refused and changes nothing; with room again, orders go in.
"$BIN/autodrone-server" --scenario "$HERE/tiny.yaml" --domain "$DOMAIN" --quiet --speed 100 --journal "$FULL/j.jsonl" --report "$WORK/j-report.json" \
  >"$WORK/server.out" 2>&1 &
SERVER=$!
PIDS+=("$SERVER")
echo_topic status --count 1 --timeout 30 >/dev/null || fail "the server did not come up: $(cat "$WORK/server.out")"
reply=$(order --to 80,20 --id before --timeout 30) || fail "the first order: $reply"
fill journal
# The journal's last page may still have room: order until a record no longer fits.
accepted=1
for i in $(seq 1 40); do
  rc=0; reply=$(order --to 20,80 --id "while-full-$i" --payload 0.1 --timeout 30) || rc=$?
  [ $rc -ne 0 ] && break
  accepted=$((accepted + 1))
done
[ $rc -ne 0 ] && echo "$reply" | grep -q 'the journal cannot be written (.*No space left on device): nothing was changed' ||
  fail "an order while the journal is full: exit $rc: $reply"
refused_id=while-full-$i
server_alive || fail "the server died of a full journal: $(cat "$WORK/server.out")"
wait_until 20 grep -q "the run waits until it can be written" "$WORK/server.out" || fail "the server did not say it holds the run: $(cat "$WORK/server.out")"
sleep 1.2  # the Status of a second ago may still be from before the hold
t1=$(status_field sim_time)
sleep 1.5
[ "$(status_field sim_time)" = "$t1" ] || fail "the run went on without its journal"
rm -f "$FULL/fill-journal"
wait_until 20 grep -q "journal: writable again" "$WORK/server.out" || fail "the run did not go on with room again: $(cat "$WORK/server.out")"
reply=$(order --to 30,20 --id after --timeout 30) || fail "an order with room again: $reply"
accepted=$((accepted + 1))
wait_until 120 bash -c "[ \"\$('$BIN/autodrone-echo' status --domain $DOMAIN --count 1 --timeout 5 | sed -E 's/.*\"delivered\":([0-9]*).*/\\1/')\" = $accepted ]" ||
  fail "the $accepted accepted orders were not all delivered: $(status_field delivered)"
kill -9 "$SERVER"
wait "$SERVER" 2>/dev/null || true
# What the full disk left resumes: the accepted orders, not the refused one.
rc=0; "$BIN/autodrone-server" --resume "$FULL/j.jsonl" --no-dds --fast --until-done --quiet --report "$WORK/resumed.json" >"$WORK/resume.out" 2>&1 || rc=$?
[ $rc -eq 0 ] || fail "resume after the full disk: exit $rc: $(cat "$WORK/resume.out")"
grep -q "\"delivered\": $accepted," "$WORK/resumed.json" && grep -q "\"orders\": $accepted," "$WORK/resumed.json" ||
  fail "the resumed run, $accepted accepted: $(grep -E '"(orders|delivered)"' "$WORK/resumed.json" | head -2)"
grep -q "\"id\": \"$refused_id\"" "$WORK/resumed.json" && fail "the refused order $refused_id is in the resumed run"
echo PASS
