#!/usr/bin/env bash
# The live view in a real browser: a server and autodrone-view on loopback,
# Debian's chromium driven by playwright-core (view_test.mjs). Screenshots go
# to WORK. Usage: view_test.sh BIN_DIR DOMAIN WORK
set -euo pipefail
BIN=$1 DOMAIN=$2 WORK=$3
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
mkdir -p "$WORK"
: "${CYCLONEDDS_URI:?the browser test runs with CYCLONEDDS_URI set to the loopback configuration}"
fail() { echo "FAIL: $*" >&2; exit 1; }
# What it needs, said plainly: CI fails rather than skips.
[ -x /usr/bin/chromium ] || fail "/usr/bin/chromium is missing: install Debian's chromium (tools/autodrone.sh test does)"
command -v node >/dev/null || fail "node is missing: install Debian's nodejs (tools/autodrone.sh test does)"
[ -d "$HERE/node_modules/playwright-core" ] || fail "playwright-core is missing: run npm ci in tests/js (tools/autodrone.sh test does)"

PIDS=()
cleanup() { for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT

# start_run NAME SCENARIO [server args...]: a server and a view; sets URL.
start_run() {
  local name=$1 scenario=$2; shift 2
  "$BIN/autodrone-server" --scenario "$scenario" --domain "$DOMAIN" --quiet "$@" >"$WORK/$name-server.out" 2>&1 &
  PIDS+=($!)
  "$BIN/autodrone-view" --port 0 --domain "$DOMAIN" >"$WORK/$name-view.out" 2>&1 &
  PIDS+=($!)
  for _ in $(seq 100); do
    URL=$(grep -o 'http://127.0.0.1:[0-9]*/' "$WORK/$name-view.out" || true)
    [ -n "$URL" ] && return 0
    sleep 0.1
  done
  fail "autodrone-view did not start: $(cat "$WORK/$name-view.out")"
}
stop_run() { cleanup; PIDS=(); }

start_run small "$HERE/view.yaml" --speed 5
node "$HERE/view_test.mjs" small "$URL" "$WORK" || fail "the page failed its checks (screenshots in $WORK)"
stop_run

# A thousand drones: the city of the sim bench, at real time.
DOMAIN=$((DOMAIN + 1))
"$BIN/autodrone-bench-sim" --drones 1000 --write-scenario "$WORK/thousand.yaml" >/dev/null
start_run thousand "$WORK/thousand.yaml" --speed 1
node "$HERE/view_test.mjs" thousand "$URL" "$WORK" || fail "the page did not keep up with 1 000 drones (screenshots in $WORK)"
stop_run
echo "browser view test passed; screenshots in $WORK"
