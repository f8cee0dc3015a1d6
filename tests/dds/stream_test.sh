#!/usr/bin/env bash
# The server streams World (once, transient-local), a DroneState for every
# drone, ObstacleState, Status and the ROS 2 topics; a late joiner gets World,
# the latest Plans and Status at once.
source "$(dirname "$0")/lib.sh"
start_server --speed 20

echo_topic world --count 1 --timeout 5 >"$WORK/world.json" || fail "no World"
grep -q '"scenario":"dds-tiny"' "$WORK/world.json" || fail "World names another scenario"
grep -q '"width":50' "$WORK/world.json" && grep -q '"height":50' "$WORK/world.json" || fail "World has the wrong size"
grep -q '"name":"home"' "$WORK/world.json" || fail "World lacks the base"

echo_topic drone_state --count 30 --timeout 10 >"$WORK/states.jsonl" || fail "no DroneState"
for id in 0 1 2; do grep -q "\"id\":$id," "$WORK/states.jsonl" || fail "no DroneState for drone $id"; done
echo_topic obstacle_state --count 1 --timeout 5 | grep -q '"name":"balloon"' || fail "no ObstacleState for the balloon"
echo_topic map --count 1 --timeout 5 | grep -q '"frame_id":"map"' || fail "no rt/map"
echo_topic drones/poses --count 1 --timeout 5 | grep -q '"poses":\[' || fail "no rt/drones/poses"
echo_topic clock --count 1 --timeout 5 | grep -q '"clock":{' || fail "no rt/clock"

# Make a plan exist (its legs are seen live), then join late: World, the
# latest Plan of every drone and Status come from history.
echo_topic plan --timeout 30 >"$WORK/plans.jsonl" &
PIDS+=($!)
sleep 0.5
order --to 30,80 --id late >/dev/null || fail "order refused"
wait_until 20 grep -q '"leg":\[{' "$WORK/plans.jsonl" || fail "no Plan with a leg"
sleep 1
start=$(date +%s%N)
echo_topic world --count 1 --timeout 3 >/dev/null || fail "a late joiner got no World"
echo_topic plan --count 3 --timeout 3 >"$WORK/late-plans.jsonl" || fail "a late joiner got no Plan"
for id in 0 1 2; do grep -q "\"drone\":$id," "$WORK/late-plans.jsonl" || fail "a late joiner got no Plan for drone $id"; done
ctl pause >/dev/null
echo_topic status --count 1 --timeout 3 | grep -q '"paused":true' || fail "a late joiner got no Status"
ms=$(( ($(date +%s%N) - start) / 1000000 ))
echo "late joiner: World, Plan, Status in $ms ms (three processes)"
"$BIN/autodrone-top" --domain "$DOMAIN" --iterations 2 >"$WORK/top.txt" || fail "autodrone-top saw no Status"
grep -q "fleet 3:" "$WORK/top.txt" && grep -q "PAUSED" "$WORK/top.txt" || fail "autodrone-top shows no fleet: $(cat "$WORK/top.txt")"
server_alive || fail "server died"
ctl stop >/dev/null
wait "$SERVER"
echo PASS
