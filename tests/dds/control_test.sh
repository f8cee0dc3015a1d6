#!/usr/bin/env bash
# pause stops sim time, step N advances it by exactly N steps, resume and
# speed work, stop ends the server cleanly.
source "$(dirname "$0")/lib.sh"
start_server --speed 5
ctl pause >/dev/null || fail "pause rejected"
sleep 0.3
s0=$(status_field steps); t0=$(status_field sim_time)
sleep 1.2
s1=$(status_field steps)
[ "$s0" = "$s1" ] || fail "paused, yet steps went from $s0 to $s1"
[ "$(status_field paused)" = true ] || fail "Status does not say paused"
ctl step 37 >/dev/null || fail "step rejected"
wait_until 5 test "$(status_field steps)" = $((s0 + 37)) || fail "step 37 from $s0 gave $(status_field steps)"
[ "$(status_field paused)" = true ] || fail "not paused after stepping"
ctl step 0 >/dev/null && fail "step 0 accepted"
ctl resume >/dev/null || fail "resume rejected"
sleep 1.5
s2=$(status_field steps)
[ "$s2" -gt $((s0 + 37)) ] || fail "resumed, yet steps stayed at $s2"
ctl step 5 >/dev/null && fail "step accepted while running"
# speed: 5x, then as fast as possible.
rtf=$(status_field real_time_factor)
awk -v r="$rtf" 'BEGIN { exit !(r > 3.5 && r < 6.5) }' || fail "at speed 5 the real-time factor is $rtf"
ctl speed 0 >/dev/null || fail "speed 0 rejected"
sleep 2
rtf=$(status_field real_time_factor)
awk -v r="$rtf" 'BEGIN { exit !(r > 20) }' || fail "as fast as possible, yet the real-time factor is $rtf"
[ "$(status_field speed)" = 0.0 ] || fail "Status does not report speed 0"
ctl speed 2 >/dev/null || fail "speed 2 rejected"
sleep 2
rtf=$(status_field real_time_factor)
awk -v r="$rtf" 'BEGIN { exit !(r > 1.5 && r < 2.5) }' || fail "at speed 2 the real-time factor is $rtf"
ctl stop >/dev/null || fail "stop rejected"
rc=0; wait "$SERVER" || rc=$?
server_alive && fail "server still running after stop"
[ $rc -eq 0 ] || fail "server exit code $rc after a stop command (expected 0): $(cat "$WORK/server.out")"
grep -q "interrupted by a stop command: expect not judged" "$WORK/server.out" || fail "server did not report the stop: $(cat "$WORK/server.out")"
# --paused: nothing steps until a resume.
start_server --paused --speed 10
sleep 1
[ "$(status_field paused)" = true ] || fail "--paused does not start paused"
[ "$(status_field steps)" = 0 ] || fail "--paused, yet $(status_field steps) steps ran"
ctl resume >/dev/null || fail "resume rejected"
wait_until 5 test "$(status_field steps)" -gt 0 || fail "resumed from --paused, yet no step ran"
ctl stop >/dev/null
wait "$SERVER" || true
echo PASS
