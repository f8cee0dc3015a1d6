#!/usr/bin/env bash
# rt/map, rt/drones/poses and rt/clock read by a subscriber built only from
# the ROS 2 definitions (tests/dds/ros2_reference), with ROS 2's QoS.
source "$(dirname "$0")/lib.sh"
SUBSCRIBER=$4
start_server --speed 10
"$SUBSCRIBER" "$DOMAIN" 50 50 2 3 || fail "the ROS 2 subscriber disagrees"
ctl stop >/dev/null
wait "$SERVER"
echo PASS
