#!/usr/bin/env bash
# With CYCLONEDDS_URI unset, server and clients fall back to the compiled-in
# loopback configuration (idl/cyclonedds.xml) and still find each other.
set -euo pipefail
BIN=$1; DOMAIN=$2; WORK=$3
HERE=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$WORK"
[ -z "${CYCLONEDDS_URI:-}" ] || { echo "FAIL: CYCLONEDDS_URI is set"; exit 1; }
"$BIN/autodrone-server" --scenario "$HERE/tiny.yaml" --domain "$DOMAIN" --speed 10 --quiet >"$WORK/server.out" 2>&1 &
SERVER=$!
trap 'kill -9 $SERVER 2>/dev/null || true' EXIT
"$BIN/autodrone-echo" status --domain "$DOMAIN" --count 1 --timeout 15 >/dev/null || { echo "FAIL: no Status"; exit 1; }
"$BIN/autodrone-ctl" stop --domain "$DOMAIN" >/dev/null
wait "$SERVER" || true
echo PASS
