# Shared by the DDS tests: real processes over loopback DDS.
# Usage in a test: source lib.sh BIN_DIR DOMAIN WORK_DIR
set -euo pipefail
BIN=$1
DOMAIN=$2
WORK=$3
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
mkdir -p "$WORK"
: "${CYCLONEDDS_URI:?every DDS test runs with CYCLONEDDS_URI set to the loopback configuration}"
PIDS=()
# kill9 PID: the process and its children (a backgrounded function is a
# subshell whose child is the client).
kill9() {
  pkill -9 -P "$1" 2>/dev/null || true
  kill -9 "$1" 2>/dev/null || true
}
cleanup() {
  for p in "${PIDS[@]}"; do kill9 "$p"; done
}
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# start_server [args...]: the tiny scenario at 20x real time unless args say otherwise.
start_server() {
  "$BIN/autodrone-server" --scenario "$HERE/tiny.yaml" --domain "$DOMAIN" --quiet "$@" >"$WORK/server.out" 2>&1 &
  SERVER=$!
  PIDS+=("$SERVER")
  # Ready when its Status arrives.
  "$BIN/autodrone-echo" status --domain "$DOMAIN" --count 1 --timeout 15 >/dev/null || fail "the server did not come up: $(cat "$WORK/server.out")"
}
# status_field NAME: the field of the latest Status.
status_field() {
  "$BIN/autodrone-echo" status --domain "$DOMAIN" --count 1 --timeout 5 | sed -E "s/.*\"$1\":([^,}]*).*/\1/"
}
# wait_until SECONDS COMMAND...: retries until it succeeds.
wait_until() {
  local until=$((SECONDS + $1)); shift
  until "$@"; do
    [ $SECONDS -lt $until ] || return 1
    sleep 0.2
  done
}
# Generous: under ASan, discovery of a fresh client can take seconds.
ctl() { "$BIN/autodrone-ctl" --domain "$DOMAIN" --timeout 30 "$@"; }
order() { "$BIN/autodrone-order" --domain "$DOMAIN" "$@"; }
echo_topic() { "$BIN/autodrone-echo" --domain "$DOMAIN" "$@"; }
server_alive() { kill -0 "$SERVER" 2>/dev/null; }
