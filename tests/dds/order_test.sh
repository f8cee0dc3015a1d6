#!/usr/bin/env bash
# An order submitted with autodrone-order is accepted and delivered: its
# delivered event arrives on the Event topic.
source "$(dirname "$0")/lib.sh"
start_server --speed 30
echo_topic event --timeout 60 >"$WORK/events.jsonl" &
ECHO=$!
PIDS+=("$ECHO")
sleep 0.5
reply=$(order --to 80,20 --payload 0.7 --id parcel-1) || fail "order rejected: $reply"
echo "$reply" | grep -q '"accepted":true' || fail "reply not accepted: $reply"
echo "$reply" | grep -q '"subject":"parcel-1"' || fail "reply names another order: $reply"
wait_until 50 grep -q '"order":"parcel-1".*"type":"delivered"\|"type":"delivered".*"order":"parcel-1"' "$WORK/events.jsonl" \
  || fail "no delivered event for parcel-1: $(tail -5 "$WORK/events.jsonl")"
# A drop point on the 20 m roof, given with its altitude, is delivered on the roof.
reply=$(order --to 21,45,20 --id roof-1) || fail "rooftop order rejected: $reply"
wait_until 60 grep -q '"order":"roof-1".*"type":"delivered"\|"type":"delivered".*"order":"roof-1"' "$WORK/events.jsonl" \
  || fail "no delivered event for roof-1: $(tail -5 "$WORK/events.jsonl")"
grep '"type":"delivered"' "$WORK/events.jsonl" | grep '"order":"roof-1"' | grep -q '"z":20\(\.0\)\?[,}]' \
  || fail "roof-1 was not delivered at the roof's 20 m: $(grep roof-1 "$WORK/events.jsonl" | tail -2)"
# Events carry consecutive sequence numbers from 0: none was lost.
seqs=$(sed -E 's/.*"seq":([0-9]+).*/\1/' "$WORK/events.jsonl")
expected=$(seq 0 $(( $(echo "$seqs" | wc -l) - 1 )))
[ "$seqs" = "$expected" ] || fail "event sequence numbers have gaps"
ctl stop >/dev/null
wait "$SERVER"
echo PASS
