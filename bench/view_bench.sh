#!/usr/bin/env bash
# The live view's figures: frames a second and bytes a frame that a page in
# Debian's chromium receives and draws, with 1 000 and 10 000 drones (the sim
# bench's city at real time; server, view and browser share this machine).
# Usage: bench/view_bench.sh BIN_DIR OUT_DIR [DRONES...]
set -euo pipefail
BIN=$1 OUT=$2; shift 2
COUNTS=("${@:-1000 10000}")
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$HERE/idl/cyclonedds.xml}
mkdir -p "$OUT"
PIDS=()
cleanup() { for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; PIDS=(); }
trap cleanup EXIT
echo "drones,frames_per_s_received,frames_per_s_drawn,bytes_per_frame,frames_sent,frames_dropped" >"$OUT/view.csv"
domain=70
for n in ${COUNTS[@]}; do
  "$BIN/autodrone-bench-sim" --drones "$n" --write-scenario "$OUT/view-$n.yaml" >/dev/null
  "$BIN/autodrone-server" --scenario "$OUT/view-$n.yaml" --domain $domain --speed 1 --quiet >"$OUT/view-$n-server.out" 2>&1 &
  PIDS+=($!)
  "$BIN/autodrone-view" --port 0 --domain $domain >"$OUT/view-$n-view.out" 2>&1 &
  VIEW=$!
  PIDS+=($VIEW)
  url=""
  for _ in $(seq 100); do url=$(grep -o 'http://127.0.0.1:[0-9]*/' "$OUT/view-$n-view.out" || true); [ -n "$url" ] && break; sleep 0.1; done
  [ -n "$url" ] || { echo "autodrone-view did not start" >&2; exit 1; }
  line=$(node "$HERE/tests/js/view_bench.mjs" "$url" "$OUT/view-$n.png")
  kill "$VIEW"; wait "$VIEW" 2>/dev/null || true
  sent=$(sed -nE 's/.* ([0-9]+) frames sent \(([0-9]+) dropped.*/\1,\2/p' "$OUT/view-$n-view.out")
  echo "$n,$line,${sent:-,}" >>"$OUT/view.csv"
  IFS=, read -r fps drawn bytes <<<"$line"
  printf "%6d drones: the page received %.1f frames/s and drew %.1f, %d bytes a frame (view: %s frames sent,dropped)\n" "$n" "$fps" "$drawn" "$bytes" "${sent:-?}"
  cleanup
  domain=$((domain + 1))
done
echo "wrote $OUT/view.csv and the screenshots $OUT/view-N.png"
