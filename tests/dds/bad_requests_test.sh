#!/usr/bin/env bash
# Every class of bad request gets a reasoned rejection; the server keeps
# running and loses nothing it had accepted: an order accepted before the
# storm is delivered.
source "$(dirname "$0")/lib.sh"
start_server --speed 30
echo_topic event --timeout 90 >"$WORK/events.jsonl" &
PIDS+=($!)
order --to 85,30 --id good >/dev/null || fail "a good order was rejected"

# rejects EXPECTED_REASON CLIENT ARGS...: the client exits 1 and the reply says why.
rejects() {
  local why=$1; shift
  local out rc=0
  out=$("$@" 2>&1) || rc=$?
  [ $rc -eq 1 ] || fail "'$*' exited $rc (expected 1): $out"
  echo "$out" | grep -q '"accepted":false' || fail "'$*' not rejected: $out"
  echo "$out" | grep -qi "$why" || fail "'$*': reason does not say '$why': $out"
}
rejects "inside an obstacle"        order --to 50,50
rejects "outside the map"           order --to 150,20
rejects "its roof is at 20"         order --to 21,45
rejects "inside an obstacle"        order --to 21,45,19
rejects "not below the highest"     order --to 30,30,30
rejects "outside the map"           order --to -1,20
rejects "unreachable"               order --to 90,90
rejects "not a finite point"        order --to nan,20
rejects "not a finite point"        order --to inf,20
rejects "payload must be >= 0"      order --to 30,30 --payload -1
rejects "exceeds the drones"        order --to 30,30 --payload 50
rejects "payload is not a finite" order --to 30,30 --payload nan
rejects "duplicate order id"        order --to 30,30 --id good
rejects "unknown command 'jump'"    ctl jump
rejects "steps must be"             ctl step 0
rejects "step needs a paused"       ctl step 3
rejects "speed must be"             ctl speed -2
rejects "speed must be"             ctl speed nan
rejects "at least 3 points"         ctl add-obstacle 1,1 2,2
rejects "height_m must be"          ctl add-obstacle 20,20 30,20 30,30 --height -5
rejects "not finite"                ctl add-obstacle 20,20 nan,20 30,30
rejects "covers no cell"            ctl add-obstacle 200,200 210,200 210,210
# A sample no client program would send (an empty client id), written raw
# through the replayer: rejected with its reason, on the Reply topic.
echo_topic reply --timeout 20 >"$WORK/replies.jsonl" &
PIDS+=($!)
sleep 0.5
printf '%s\n' '{"autodrone_recording":1}' \
  '{"t":0,"topic":"autodrone/order_request","sample":{"client_id":"","request_id":7,"order_id":"raw","x":30.0,"y":30.0,"payload_kg":0.5,"deadline_s":-1.0,"priority":0}}' \
  '{"t":0,"topic":"autodrone/command_request","sample":{"client_id":"","request_id":8,"command":"pause","steps":0,"value":0.0,"polygon":[],"height_m":0.0}}' \
  >"$WORK/raw.jsonl"
"$BIN/autodrone-replay" "$WORK/raw.jsonl" --domain "$DOMAIN" --requests >/dev/null 2>&1 || fail "could not write the raw samples"
wait_until 10 test "$(grep -c '"reason":"client_id is empty"' "$WORK/replies.jsonl")" -ge 2 || fail "raw samples without a client id were not rejected: $(cat "$WORK/replies.jsonl")"
[ "$(status_field paused)" = false ] || fail "a rejected pause paused the server"
# A usage error never reaches the server: exit 2.
rc=0; "$BIN/autodrone-order" --domain "$DOMAIN" --to 3 >/dev/null 2>&1 || rc=$?
[ $rc -eq 2 ] || fail "a malformed --to exited $rc, expected 2"
# A good command still works, and so does a good obstacle.
ctl add-obstacle 20,60 26,60 26,66 20,66 --height 50 >/dev/null || fail "a good obstacle was rejected"
server_alive || fail "the server died"
wait_until 80 grep -q '"order":"good".*"type":"delivered"\|"type":"delivered".*"order":"good"' "$WORK/events.jsonl" \
  || fail "the order accepted before the bad requests was not delivered"
grep -q '"type":"obstacle_added"' "$WORK/events.jsonl" || fail "no obstacle_added event"
ctl stop >/dev/null
wait "$SERVER"
echo PASS
