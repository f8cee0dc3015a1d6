#!/usr/bin/env bash
# scenarios/stress/dds-burst.yaml with real clients: a burst of 100 orders from
# four clients at once (a fifth of them bad), thirty subscribers joining and
# dying, one stalled subscriber. Every request is answered; the server keeps its
# pace and its memory; once every order has settled, a stop ends the run and
# its expect: block (every order settled, nobody hit) gives the exit code.
source "$(dirname "$0")/lib.sh"
SPEED=40
rm -f "$WORK"/replies-*.jsonl
"$BIN/autodrone-server" --scenario "$HERE/../../scenarios/stress/dds-burst.yaml" --domain "$DOMAIN" --speed $SPEED --quiet \
  --report "$WORK/report.json" >"$WORK/server.out" 2>&1 &
SERVER=$!
PIDS+=("$SERVER")
echo_topic status --count 1 --timeout 15 >/dev/null || fail "the server did not come up"
rss() { awk '/VmRSS/ {print $2}' /proc/$SERVER/status; }
rss0=$(rss)
# A stalled subscriber: its output pipe is never read, so it stops taking.
( "$BIN/autodrone-echo" --domain "$DOMAIN" event | sleep 600 ) &
PIDS+=($!)
# The burst: four clients, 25 orders each, every fifth one bad.
burst() {
  local c=$1 i x y
  for i in $(seq 1 25); do
    x=$(( (c * 97 + i * 37) % 380 + 10 )); y=$(( (c * 53 + i * 71) % 280 + 10 ))
    if [ $((i % 5)) -eq 0 ]; then x=90; y=70; fi   # inside a building: must be rejected
    out=$("$BIN/autodrone-order" --domain "$DOMAIN" --to "$x,$y" --payload 0.5 --id "burst-$c-$i" --timeout 60 2>&1) || true
    echo "$out" >>"$WORK/replies-$c.jsonl"
  done
}
for c in 1 2 3 4; do burst $c & done
# Subscribers joining and leaving meanwhile.
for k in $(seq 1 30); do
  echo_topic drone_state >/dev/null 2>&1 &
  p=$!
  sleep 0.2
  kill9 "$p"
done
wait_until 120 test "$(cat "$WORK"/replies-*.jsonl 2>/dev/null | grep -c '"accepted"')" -ge 100 \
  || fail "only $(cat "$WORK"/replies-*.jsonl | grep -c '"accepted"') of 100 requests answered"
accepted=$(cat "$WORK"/replies-*.jsonl | grep -c '"accepted":true')
rejected=$(cat "$WORK"/replies-*.jsonl | grep '"accepted":false' | grep -vc '"reason":""')
[ $((accepted + rejected)) -eq 100 ] || fail "$accepted accepted + $rejected rejected with a reason != 100"
[ "$rejected" -ge 20 ] || fail "only $rejected rejections; the 20 orders inside a building must be rejected"
rtf=$(status_field real_time_factor)
awk -v r="$rtf" -v s=$SPEED 'BEGIN { exit !(r > 0.7 * s) }' || fail "real-time factor $rtf under load, asked $SPEED"
rss1=$(rss)
echo "accepted $accepted, rejected $rejected; real-time factor $rtf; server RSS $rss0 -> $rss1 kB"
[ $((rss1 - rss0)) -lt 65536 ] || fail "server memory grew by $(( (rss1 - rss0) / 1024 )) MB"
# Then every order settles (delivered or rejected with a reason), and a stop
# ends the run: its expect: block decides the exit code.
settled() {
  local st; st=$(echo_topic status --count 1 --timeout 5)
  local o d r
  o=$(echo "$st" | sed -E 's/.*"orders":([0-9]+).*/\1/'); d=$(echo "$st" | sed -E 's/.*"delivered":([0-9]+).*/\1/')
  r=$(echo "$st" | sed -E 's/.*"rejected":([0-9]+).*/\1/')
  [ "$o" -ge $((accepted + 20)) ] && [ $((d + r)) -eq "$o" ]   # the burst's and the stream's 20
}
wait_until 600 settled || fail "orders still unsettled: $(echo_topic status --count 1 --timeout 5)"
ctl stop >/dev/null
rc=0; wait "$SERVER" || rc=$?
[ $rc -eq 0 ] || fail "the run's expect: failed (exit $rc): $(cat "$WORK/server.out")"
grep -q '"delivered": ' "$WORK/report.json" || fail "no report"
echo PASS
