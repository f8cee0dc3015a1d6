#!/usr/bin/env bash
# DDS Security with real processes: a development PKI (tools/make_pki.sh), a
# server with --secure. The operator orders and commands; the viewer reads
# the state but its orders and commands are refused; an intruder whose
# certificate comes from another CA, and a plain unsecured participant, see
# nothing and change nothing.
source "$(dirname "$0")/lib.sh"
SRC=$(cd "$HERE/../.." && pwd)
rm -rf "$WORK/pki" "$WORK/intruder"
bash "$SRC/tools/make_pki.sh" "$WORK/pki" >/dev/null || fail "make_pki.sh"
bash "$SRC/tools/make_pki.sh" "$WORK/intruder" --participants operator >/dev/null || fail "make_pki.sh for the intruder"
for set in server operator viewer; do
  for f in identity_ca.pem permissions_ca.pem governance.p7s permissions.p7s cert.pem key.pem; do
    [ -s "$WORK/pki/$set/$f" ] || fail "pki: $set/$f is missing"
  done
done
"$BIN/autodrone-server" --scenario "$HERE/tiny.yaml" --domain "$DOMAIN" --quiet --speed 20 --secure "$WORK/pki/server" >"$WORK/server.out" 2>&1 &
SERVER=$!
PIDS+=("$SERVER")
as() { local who=$1; shift; "$@" --domain "$DOMAIN" --secure "$who"; }
status() { as "$WORK/pki/$1" "$BIN/autodrone-echo" status --count 1 --timeout "${2:-15}"; }
status operator 30 >/dev/null || fail "the secured server's Status did not reach the operator: $(cat "$WORK/server.out")"

# The operator orders and commands.
reply=$(as "$WORK/pki/operator" "$BIN/autodrone-order" --to 80,20 --id op-1 --timeout 30) || fail "the operator's order: $reply"
echo "$reply" | grep -q '"accepted":true' || fail "the operator's order was not accepted: $reply"
reply=$(as "$WORK/pki/operator" "$BIN/autodrone-ctl" pause --timeout 30) || fail "the operator's pause: $reply"
status viewer | grep -q '"paused":true' || fail "the operator's pause did not take"
as "$WORK/pki/operator" "$BIN/autodrone-ctl" resume --timeout 30 >/dev/null || fail "the operator's resume"

# The viewer reads the state, and is refused when it orders or commands.
status viewer | grep -q '"orders":1' || fail "the viewer does not read the Status: $(status viewer 2>&1)"
as "$WORK/pki/viewer" "$BIN/autodrone-echo" drone_state --count 3 --timeout 15 >/dev/null || fail "the viewer does not read DroneState"
rc=0; out=$(as "$WORK/pki/viewer" "$BIN/autodrone-order" --to 80,20 --id view-1 --timeout 5 2>&1) || rc=$?
[ $rc -ne 0 ] && echo "$out" | grep -q "Not Allowed By Security (the permissions of this participant's --secure set do not grant it)" ||
  fail "the viewer's order: exit $rc: $out"
rc=0; out=$(as "$WORK/pki/viewer" "$BIN/autodrone-ctl" stop --timeout 5 2>&1) || rc=$?
[ $rc -ne 0 ] && echo "$out" | grep -q "Not Allowed By Security" || fail "the viewer's stop: exit $rc: $out"

# The intruder (a certificate from another CA) and a plain participant see nothing and change nothing.
rc=0; as "$WORK/intruder/operator" "$BIN/autodrone-echo" status --count 1 --timeout 5 >"$WORK/intruder-status.out" 2>&1 || rc=$?
[ $rc -ne 0 ] && ! grep -q '"sim_time"' "$WORK/intruder-status.out" || fail "the intruder read the Status"
rc=0; as "$WORK/intruder/operator" "$BIN/autodrone-order" --to 80,20 --id intruder-1 --timeout 5 >"$WORK/intruder-order.out" 2>&1 || rc=$?
[ $rc -ne 0 ] || fail "the intruder's order was answered: $(cat "$WORK/intruder-order.out")"
rc=0; as "$WORK/intruder/operator" "$BIN/autodrone-ctl" stop --timeout 5 >/dev/null 2>&1 || rc=$?
[ $rc -ne 0 ] || fail "the intruder's stop was answered"
rc=0; "$BIN/autodrone-echo" status --domain "$DOMAIN" --count 1 --timeout 5 >"$WORK/plain-status.out" 2>&1 || rc=$?
[ $rc -ne 0 ] && ! grep -q '"sim_time"' "$WORK/plain-status.out" || fail "a plain participant read the Status"
rc=0; "$BIN/autodrone-order" --domain "$DOMAIN" --to 80,20 --id plain-1 --timeout 5 >/dev/null 2>&1 || rc=$?
[ $rc -ne 0 ] || fail "a plain participant's order was answered"
rc=0; "$BIN/autodrone-ctl" --domain "$DOMAIN" stop --timeout 5 >/dev/null 2>&1 || rc=$?
[ $rc -ne 0 ] || fail "a plain participant's stop was answered"
server_alive || fail "the server stopped: $(cat "$WORK/server.out")"
st=$(status viewer)
echo "$st" | grep -q '"orders":1,' || fail "an order other than the operator's got in: $st"
echo "$st" | grep -q '"paused":false' || fail "the run is not running: $st"

# A set with a file missing is a usage error naming it.
mkdir -p "$WORK/half" && cp "$WORK/pki/viewer/"*.pem "$WORK/half/" && rm "$WORK/half/key.pem"
rc=0; out=$("$BIN/autodrone-echo" status --domain "$DOMAIN" --secure "$WORK/half" --count 1 --timeout 1 2>&1) || rc=$?
[ $rc -ne 0 ] && echo "$out" | grep -q "governance.p7s is missing" || fail "an incomplete set: exit $rc: $out"
reply=$(as "$WORK/pki/operator" "$BIN/autodrone-ctl" stop --timeout 30) || fail "the operator's stop: $reply"
wait "$SERVER" || fail "the server's exit after the stop"
echo PASS
