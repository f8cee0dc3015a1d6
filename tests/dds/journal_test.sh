#!/usr/bin/env bash
# kill -9 of a server with a journal, under load, three times at random
# moments, each time resumed with --resume: two clients keep ordering (each
# re-sending until answered, across the crashes), a third changes the speed.
# At the end: 0 accepted orders lost, none delivered twice (as a subscriber
# that stayed up all along saw it), every reply a client got honoured, and
# the clients were told that the server resumed.
#   journal_test.sh BIN_DIR DOMAIN WORK [ROS2_SUBSCRIBER] (lib.sh)
source "$(dirname "$0")/lib.sh"
RANDOM=${AUTODRONE_TEST_SEED:-$(date +%s)}
echo "random seed $RANDOM (AUTODRONE_TEST_SEED replays it)"
J=$WORK/journal.jsonl
rm -f "$J" "$WORK"/*.reply "$WORK"/*.done "$WORK/server.out"
serve() {
  "$BIN/autodrone-server" --domain "$DOMAIN" --quiet --speed 20 --report "$WORK/report.json" "$@" >>"$WORK/server.out" 2>&1 &
  SERVER=$!
  PIDS+=("$SERVER")
  "$BIN/autodrone-echo" status --domain "$DOMAIN" --count 1 --timeout 30 >/dev/null || fail "the server did not come up: $(tail -5 "$WORK/server.out")"
}
serve --scenario "$HERE/tiny.yaml" --journal "$J"
echo_topic event >"$WORK/events.jsonl" 2>/dev/null &
PIDS+=($!)
sleep 1
# Two clients, twelve orders each, one after the other; one of them is into the tower (refused).
spots=(80,20 20,80 30,20 70,40 10,60 85,50 50,85 65,15 12,30 90,10 30,70 70,65)
client() {
  local i
  for i in $(seq 0 11); do
    local to=${spots[$(((i + $2) % 12))]}
    [ "$1" = c1 ] && [ $i -eq 4 ] && to=50,50
    local rc=0
    "$BIN/autodrone-order" --domain "$DOMAIN" --id "$1-$i" --to "$to" --payload 0.4 --timeout 90 >"$WORK/$1-$i.reply" 2>>"$WORK/$1.err" || rc=$?
    echo "$1-$i $rc" >>"$WORK/$1.done"
    sleep 0.$((5 + RANDOM % 5))  # spread over the crashes
  done
}
client c1 0 &
C1=$!
client c2 5 &
C2=$!
PIDS+=("$C1" "$C2")
for k in 1 2 3; do
  ms=$((1200 + RANDOM % 2500))
  sleep "$(printf '%d.%03d' $((ms / 1000)) $((ms % 1000)))"
  server_alive || fail "the server died by itself before kill $k: $(tail -5 "$WORK/server.out")"
  if [ $k -eq 2 ]; then
    reply=$(ctl speed 25) || fail "speed 25 refused: $reply"
  fi
  kill -9 "$SERVER"
  wait "$SERVER" 2>/dev/null || true
  echo "kill $k at +$ms ms: $(grep -c '"request"' "$J") requests journaled"
  sleep 0.3
  serve --resume "$J"
done
wait "$C1" "$C2"
grep -q "resumed .*journal.jsonl at t = " "$WORK/server.out" || fail "the server did not say it resumed: $(tail -5 "$WORK/server.out")"
[ "$(status_field resumed)" = true ] || fail "Status does not say resumed"
case "$(status_field speed)" in 25 | 25.0) ;; *) false ;; esac || fail "the speed command accepted before a crash was lost: speed $(status_field speed)"
accepted=$(grep -l '"accepted":true' "$WORK"/*.reply | xargs -n1 basename | sed 's/\.reply$//' | sort)
refused=$(grep -l '"accepted":false' "$WORK"/*.reply | xargs -n1 basename | sed 's/\.reply$//' | sort)
n=$(echo "$accepted" | wc -l)
[ "$n" -eq 23 ] || fail "expected 23 accepted orders (24, one into the tower), got $n; refused: $refused; $(cat "$WORK"/*.err 2>/dev/null | tail -3)"
[ "$refused" = c1-4 ] || fail "refused: $refused (expected only c1-4, into the tower)"
wait_until 120 bash -c "[ \"\$(grep -c '\"type\":\"delivered\"' '$WORK/events.jsonl')\" -ge $n ]" ||
  fail "not every accepted order was delivered: $(grep -c '"type":"delivered"' "$WORK/events.jsonl") of $n"
reply=$(ctl stop) || fail "stop: $reply"
wait "$SERVER" || true
# Each accepted order delivered exactly once, as the subscriber saw it, and in the final report.
for id in $accepted; do
  c=$(grep '"type":"delivered"' "$WORK/events.jsonl" | grep -c "\"order\":\"$id\"")
  [ "$c" -eq 1 ] || fail "$id: delivered $c times"
  grep -A3 "\"id\": \"$id\"" "$WORK/report.json" >/dev/null || fail "$id is not in the final report"
done
delivered=$(grep -o '"delivered": [0-9]*' "$WORK/report.json" | head -1 | grep -o '[0-9]*$')
[ "$delivered" -eq "$n" ] || fail "the final report says $delivered delivered, expected $n"
grep '"type":"delivered"' "$WORK/events.jsonl" | grep -q '"order":"c1-4"' && fail "the refused order was delivered"
echo "journal: 3 kill -9 under load, $n accepted orders delivered once each"
